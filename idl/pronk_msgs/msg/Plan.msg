# One periodic pronking stride from the planner, mirror of pronk::Plan
# (pronk.plan/1, docs/planner.md). Published latched on /pronk/reference and
# returned by the /pronk/plan service.
# Nodes k = 0..n_nodes; sagittal state order x, z, pitch, xd, zd, pitch_rate;
# sagittal input order hind_thigh, hind_calf, front_thigh, front_calf.

builtin_interfaces/Time stamp
string format  # pronk.plan/1
string case_name  # elastic, stiff, or a user name
PlanParams params
int32 n_nodes  # [1] N, number of intervals; there are N+1 nodes
int32 n_td  # [1] touchdown node index
int32 n_to  # [1] take-off node index
float64 h_s  # [s] nominal interval length
float64[] t_s  # [s] node times, N+1
float64[] x  # [m, m, rad, m/s, m/s, rad/s] node states, 6 per node, (N+1)*6 flattened node-major
float64[] u  # [N m] inputs, 4 per interval, N*4 flattened
float64[] joint_angles_rad  # [rad] sagittal joint angles, 4 per node, (N+1)*4; valid where joint_angles_valid
bool[] joint_angles_valid  # [1] N+1 flags, true on stance nodes where joint_angles_rad is set
float64 foot_x_hind_m  # [m] hind foot contact position
float64 foot_x_front_m  # [m] front foot contact position
float64 cot  # [1] cost of transport
float64 energy_j  # [J] positive mechanical work per stride
float64 distance_m  # [m] distance travelled per stride
float64 avg_speed_mps  # [m/s] average forward speed
SolverInfo solver
