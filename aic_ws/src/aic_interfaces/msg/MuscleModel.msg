# A decision of the muscle-model learner (aic_estimator muscle_model_learner): the muscle-length model in force
# from the control tick of header.stamp (sim time) on. The learner sends one for every decision slot (every
# model_update_period of sim time), so that a node in lockstep knows when it holds the decision for a tick: a
# new version with its arrays, or the version in force with the arrays empty (a node that starts late gets
# the arrays from the latched history).
std_msgs/Header header
uint32 version                  # the model's version: 0 = the start model, +1 per accepted update
string[] muscle_name            # the description's muscles, in order
uint32[] term_count             # polynomial coefficients per muscle (the start polynomial's monomials)
float64[] coefficients          # every muscle's coefficients, concatenated in muscle order
float64[] stretch_compliance    # m/N per muscle: the encoder reads l(theta) - stretch_compliance (T - T_bias)
string report                   # what the learner decided and why (free text, for people)
