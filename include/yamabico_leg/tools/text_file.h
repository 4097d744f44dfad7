// Reading a whole text file (leg_plan's --file and --config). ROS-free.
#pragma once

#include <cstddef>
#include <string>

namespace yamabico_leg {
namespace tools {

// Reads all of `path` ("-": standard input) into `text`, without a leading UTF-8 byte order mark
// (editors on Windows write one; the command parser and YAML take the text after it). False and
// `error` naming the path ("cfg/: cannot read: Is a directory", "x.leg: cannot open: No such file
// or directory", "big.leg: larger than 16777216 bytes") otherwise.
bool readTextFile(const std::string& path, std::string* text, std::string* error,
                  std::size_t max_bytes = 16u << 20);

// `text` without a leading UTF-8 byte order mark (EF BB BF).
std::string withoutByteOrderMark(std::string text);

}  // namespace tools
}  // namespace yamabico_leg
