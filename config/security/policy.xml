<?xml version="1.0" encoding="UTF-8"?>
<!-- pronk's SROS2 access policy (docs/security.md). `pronk security generate-artifacts` with
     this file (-p) and config/security/governance.xml turns it into signed permissions, as
     `ros2 security generate_artifacts -k KEYSTORE -p policy.xml` does with sros2.
     Command topics: /pronk/joint_command, /pronk/feedforward (learner, controller only),
     /pronk/estop (operator only); bridge lifecycle services /pronk/hw_bridge/* (learner,
     controller only). Everyone may read every topic. A deny rule is checked before the allow
     rules, so "DENY ... ALLOW /*" means "everything but". -->
<policy version="0.2.0">
  <enclaves>
    <!-- The learner (pronk-learner) and the controller (planner/tracking side) command the robot. -->
    <enclave path="/pronk/learner">
      <profiles>
        <profile ns="/" node="learner">
          <topics publish="DENY"><topic>/pronk/estop</topic></topics>
          <topics publish="ALLOW" subscribe="ALLOW"><topic>/*</topic></topics>
          <services request="ALLOW"><service>/*</service></services>
          <services reply="DENY"><service>/pronk/hw_bridge/*</service></services>
          <services reply="ALLOW"><service>/*</service></services>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/pronk/controller">
      <profiles>
        <profile ns="/" node="controller">
          <topics publish="DENY"><topic>/pronk/estop</topic></topics>
          <topics publish="ALLOW" subscribe="ALLOW"><topic>/*</topic></topics>
          <services request="ALLOW"><service>/*</service></services>
          <services reply="DENY"><service>/pronk/hw_bridge/*</service></services>
          <services reply="ALLOW"><service>/*</service></services>
        </profile>
      </profiles>
    </enclave>
    <!-- The only enclave that may publish the e-stop. -->
    <enclave path="/pronk/operator">
      <profiles>
        <profile ns="/" node="operator">
          <topics publish="ALLOW" subscribe="ALLOW"><topic>/pronk/estop</topic></topics>
          <topics subscribe="ALLOW"><topic>/*</topic></topics>
          <services request="ALLOW"><service>/pronk/hw_bridge/get_state</service></services>
          <!-- what every rclcpp/rclpy node (e.g. the dashboard) publishes and serves: logging, parameters -->
          <topics publish="ALLOW"><topic>/rosout</topic><topic>/parameter_events</topic></topics>
          <services reply="ALLOW">
            <service>/*/describe_parameters</service>
            <service>/*/get_parameter_types</service>
            <service>/*/get_parameters</service>
            <service>/*/get_type_description</service>
            <service>/*/list_parameters</service>
            <service>/*/set_parameters</service>
            <service>/*/set_parameters_atomically</service>
          </services>
        </profile>
      </profiles>
    </enclave>
    <!-- The hardware bridge: executes commands, serves its lifecycle, publishes states. -->
    <enclave path="/pronk/hw_bridge">
      <profiles>
        <profile ns="/pronk" node="hw_bridge">
          <topics publish="DENY">
            <topic>/pronk/joint_command</topic>
            <topic>/pronk/feedforward</topic>
            <topic>/pronk/estop</topic>
          </topics>
          <topics publish="ALLOW" subscribe="ALLOW"><topic>/*</topic></topics>
          <services reply="ALLOW"><service>/pronk/hw_bridge/*</service></services>
        </profile>
      </profiles>
    </enclave>
    <!-- The simulator (pronk-sim-node): same rights as the bridge for its own services. -->
    <enclave path="/pronk/sim">
      <profiles>
        <profile ns="/pronk" node="sim">
          <topics publish="DENY">
            <topic>/pronk/joint_command</topic>
            <topic>/pronk/feedforward</topic>
            <topic>/pronk/estop</topic>
          </topics>
          <topics publish="ALLOW" subscribe="ALLOW"><topic>/*</topic></topics>
          <services reply="DENY"><service>/pronk/hw_bridge/*</service></services>
          <services reply="ALLOW"><service>/*</service></services>
        </profile>
      </profiles>
    </enclave>
    <!-- Planner, estimator and other producers of non-command data. -->
    <enclave path="/pronk/planner">
      <profiles>
        <profile ns="/" node="planner">
          <topics publish="DENY">
            <topic>/pronk/joint_command</topic>
            <topic>/pronk/feedforward</topic>
            <topic>/pronk/estop</topic>
          </topics>
          <topics publish="ALLOW" subscribe="ALLOW"><topic>/*</topic></topics>
          <services request="DENY" reply="DENY"><service>/pronk/hw_bridge/*</service></services>
          <services request="ALLOW" reply="ALLOW"><service>/*</service></services>
        </profile>
      </profiles>
    </enclave>
    <!-- Read-only observers: dashboard, recorder, `pronk topic echo`. -->
    <enclave path="/pronk/monitor">
      <profiles>
        <profile ns="/" node="monitor">
          <topics subscribe="ALLOW"><topic>/*</topic></topics>
          <services request="ALLOW"><service>/pronk/hw_bridge/get_state</service></services>
          <!-- what every rclcpp/rclpy node (e.g. the dashboard) publishes and serves: logging, parameters -->
          <topics publish="ALLOW"><topic>/rosout</topic><topic>/parameter_events</topic></topics>
          <services reply="ALLOW">
            <service>/*/describe_parameters</service>
            <service>/*/get_parameter_types</service>
            <service>/*/get_parameters</service>
            <service>/*/get_type_description</service>
            <service>/*/list_parameters</service>
            <service>/*/set_parameters</service>
            <service>/*/set_parameters_atomically</service>
          </services>
        </profile>
      </profiles>
    </enclave>
  </enclaves>
</policy>
