# One motion command (paper 2.1): operation in speed { until condition } [ and stop ].
uint8 GOSTRAIGHT=0
uint8 TURN=1
uint8 SPIN=2

uint8 operation
float64 radius    # m, turn only; > 0 steers left
float64 speed     # m/s: centre speed (gostraight, turn), right wheel speed (spin)
TerminatingCondition[] until  # ends at the first satisfied; empty: never ends by itself
bool stop         # "and stop": come to rest exactly when the (single) condition is met
string tag        # the sender's label, echoed in every reply about this command
