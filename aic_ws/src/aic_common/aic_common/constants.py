"""Constants that more than one node needs, each defined once. No rclpy."""

KGF = 9.80665
"""N per kilogram-force (standard gravity): the tensions of the paper and of the tables are in kgf."""

PAPER_STIFFNESS = 10.0 * KGF / 0.01
"""N/m: the agonists' muscle stiffness k of the paper's experiments (section 5: k = 10, in kgf/cm), the
antagonist inhibition's ``stiffness`` default."""

LOCKSTEP_DEFAULT = False
"""Every node's ``lockstep`` parameter (the sim's included): real time unless told otherwise, as a robot
runs. Nodes started one by one from their config files (`ros2 run ... --params-file config/<node>.yaml`) then
form one real-time graph whose stale-input fallbacks are on. Lockstep (the sim steps once per answered
command; reproducible runs) is the experiment harness's choice: `scripts/launch_graph.sh --mode lockstep`
and run_experiment set ``lockstep:=true`` on every node."""

MUSCLE_LENGTH_UNCERTAINTY = 1e-3
"""m: standard deviation of a muscle length reading as the estimator sees it, the encoder together with
the geometric model's error (the EKF's ``length_noise``). The same number sizes jaic_intent's band: an
error theta_target - theta that would change no muscle length by more than this is inside the estimate's
own uncertainty."""

PER_TICK_TOPICS = ('/muscle_states', '/ground_truth/joint_states', '/clock', '/estimated_joint_states',
                   '/muscle_stiffness', '/muscle_tension_targets', '/muscle_commands')
"""Topics with one message per sim tick, stamped with the tick (when their node runs): the sim's, then the
tick path's in its order. The recorder accounts for each of their ticks, the analysis checks them."""
