# The evaluation of one team for one lifetime (paper 4.4; gacc_ros.evaluation.EvalResult).
# Per-robot arrays are flattened row-major; n = robots.
string env                 # environment name
uint64 seed                # lifetime seed (epoch e starts from SeedSequence([seed, e]))
uint32 generation          # generation the team was evaluated in (1 = first)
uint32 team_index          # index of the lifetime among its generation's, in evaluation order
uint32 robots              # n, robots in the team
float64 fitness            # mean over epochs of blocks placed in correct sequence
uint32[] placed            # blocks placed per epoch, length E
uint32[] behaviour         # behaviour counts, shape [n, 8] (gacc_ros.world.actions.Behaviour)
uint32[] switches          # action switches A per robot (equation 1), length n
uint32[] possible_switches # possible action switches N per robot, length n
float64[] specialization   # degree of specialization S = A / N per robot, length n, in [0, 1]
uint32[] faults            # steps without a valid motor command per robot (graph evaluation), length n
