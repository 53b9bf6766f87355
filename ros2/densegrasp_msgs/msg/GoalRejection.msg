# Why the server rejected a Pick goal (the action goal response carries only a boolean).
# Published on <action name>/rejections, e.g. /densegrasp/pick/rejections.
unique_identifier_msgs/UUID goal_id
# A Pick ERROR_* constant: ERROR_UNKNOWN_OBJECT, ERROR_INVALID_GOAL or ERROR_BUSY.
uint8 error_code
string reason
