# GACC environments (paper Table 3) and construction schemas (Table 2), plus the seven
# shaping tasks of section 4.2. Loaded and validated by gacc_ros/task/environments.py.
schemas:
  s1: "A(E) B(E) B(S) B(E) B(E) B(E) B(S) B(E) B(S) A(End)"   # environments 1, 6
  s2: "A(E) B(E) B(S) A(E) B(E) B(E) A(S) B(E) B(S) A(End)"   # environments 2, 7
  s3: "B(S) A(S) B(E) A(E) B(N) A(N) B(E) A(E) B(S) A(End)"   # environments 3, 8
  s4: "B(E) A(E) A(S) B(E) A(E) A(E) B(S) A(E) A(S) B(End)"   # environments 4, 9
  s5: "B(E) A(E) A(S) B(E) A(E) A(E) A(S) A(E) B(S) B(End)"   # environments 5, 10

environments:
  "1":  {blocks_a: 2,  blocks_b: 8,  structures: 1,  schema: s1}
  "2":  {blocks_a: 14, blocks_b: 6,  structures: 2,  schema: s2}
  "3":  {blocks_a: 20, blocks_b: 10, structures: 3,  schema: s3}
  "4":  {blocks_a: 22, blocks_b: 18, structures: 4,  schema: s4}
  "5":  {blocks_a: 30, blocks_b: 20, structures: 5,  schema: s5}
  "6":  {blocks_a: 45, blocks_b: 15, structures: 6,  schema: s1}
  "7":  {blocks_a: 52, blocks_b: 18, structures: 7,  schema: s2}
  "8":  {blocks_a: 68, blocks_b: 12, structures: 8,  schema: s3}
  "9":  {blocks_a: 80, blocks_b: 10, structures: 9,  schema: s4}
  "10": {blocks_a: 94, blocks_b: 6,  structures: 10, schema: s5}

# Section 4.2. The paper gives no fitness functions; ours are in gacc_ros/task/fitness.py and
# docs/interpretations.md. Robots and blocks start inside a spawn box so that the tasks can be
# solved within one lifetime (interpretation I-11).
shaping:
  shape-1: {robots: 2, blocks_a: 0, blocks_b: 0, fitness: avoid,        spawn_box: 0.6}
  shape-2: {robots: 1, blocks_a: 1, blocks_b: 0, fitness: detect_a,     spawn_box: 0.6}
  shape-3: {robots: 1, blocks_a: 0, blocks_b: 1, fitness: detect_b,     spawn_box: 0.6}
  shape-4: {robots: 1, blocks_a: 1, blocks_b: 0, fitness: grip_a,       spawn_box: 0.3}
  shape-5: {robots: 1, blocks_a: 0, blocks_b: 1, fitness: grip_b,       spawn_box: 0.3}
  # 6 and 7 end in a placed block, over the whole arena, with the robot's light set for the
  # task's type from the start, so that the shaped controller forages for whatever type it is
  # set for (I-11)
  shape-6: {robots: 1, blocks_a: 20, blocks_b: 0, fitness: transport_a, light: a}
  shape-7: {robots: 1, blocks_a: 0, blocks_b: 20, fitness: transport_b, light: b}
  # 8 (ours, shaping_tasks 8): the whole task of environment 4 for one robot, both types, the
  # light set for A or B at random as in the evolution phase, so that the shaped controller
  # forages for either type it is set for (I-11b)
  shape-8: {robots: 1, blocks_a: 22, blocks_b: 18, structures: 4, schema: s4, fitness: transport_ab}
