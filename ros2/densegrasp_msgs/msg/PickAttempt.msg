# One attempt of a Pick goal. failure_code is a Pick ERROR_* constant (ERROR_NONE on success).
uint32 number
bool success
uint8 failure_code
string failure_reason
float64 grasp_score
