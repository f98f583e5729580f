# Progress of the iterative learner, published on /pronk/learning_status.

uint8 STATE_IDLE = 0
uint8 STATE_RUNNING = 1
uint8 STATE_CONVERGED = 2
uint8 STATE_STOPPED = 3
uint8 STATE_FAILED = 4

builtin_interfaces/Time stamp
string mode  # episodic or continuous
uint8 state  # [1] STATE_*
uint32 iteration  # [1] current iteration
uint32 max_iterations  # [1]
float64 mae  # [1] MAE of the last iteration
float64 best_mae  # [1] best MAE so far
float64 cot  # [1] CoT of the last iteration
float64[] weights  # [N m] current basis weights alpha
string message  # free text
