# Seconds spent per stage, summed over all attempts of a goal.
float64 perceive
float64 plan
float64 execute
float64 verify
float64 total
