"""One-off studies of this world and its teams, run by `gacc study` and scripts/, not by the
grid: can specialization emerge here, the roles a team can express, the hand-written reference
strategies, the two worlds compared, and what CONE's self-regulation did over a run."""
