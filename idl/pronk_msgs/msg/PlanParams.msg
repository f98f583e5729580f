# Physical parameters of the sagittal SLIP model, mirror of pronk::PlanParams.
# The 2D model lumps left/right legs: stiffness is twice the 3D value.

float64 m_kg  # [kg] trunk + legs mass
float64 j_kgm2  # [kg m^2] pitch inertia
float64 g_mps2  # [m/s^2] gravity
float64 l_thigh_m  # [m]
float64 l_calf_m  # [m]
float64 l_trunk_m  # [m] half distance between hips
float64 l_virt_m  # [m] virtual leg length at rest
float64 theta_virt_rad  # [rad] virtual leg angle
float64[4] k_nm_per_rad  # [N m/rad] spring stiffness per sagittal joint (hind_thigh, hind_calf, front_thigh, front_calf)
float64[4] theta0_rad  # [rad] spring rest angles per sagittal joint
