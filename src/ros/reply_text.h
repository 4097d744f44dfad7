// One reply as one line of text, as leg_cmd prints it and the rviz panel lists it:
//   "<stamp> <KIND> id=<id>[ tag=<tag>][ <variable>=<value>][ (<detail>)][ | <leg status>]"
#pragma once

#include <string>

#include "yamabico_leg/LegStatus.h"
#include "yamabico_leg/Reply.h"

namespace yamabico_leg {

// The leg status part: "XX=... YY=... DD=... SS=... XXO=... YYO=... DDO=... SSO=... VR=... VL=...
// STR=0|1 CNS=0|1" (SI units, 6 decimals).
std::string formatStatus(const LegStatus& status);

// The reply; with_status: followed by " | " and formatStatus() of its status.
std::string formatReply(const Reply& reply, bool with_status);

}  // namespace yamabico_leg
