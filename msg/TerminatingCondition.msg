# <terminating condition> of the paper (2.2.1 (5)).
uint8 VARIABLE=0  # variable = value; variable: XX YY DD SS XXO YYO DDO SSO VL VR
uint8 SPEED=1     # speed = value (centre speed; right wheel speed for spin)
uint8 STR=2       # moving straight
uint8 CNS=3       # both wheels at constant speed

uint8 kind
string variable   # VARIABLE only (case-insensitive; XX0 YY0 DD0 SS0 accepted)
float64 value     # VARIABLE and SPEED: the target, SI units
