# The paper's results as data, for gacc report (gacc_ros/analysis/report/).
# Source: the paper, Table 6 (Nitschke, Schut, Eiben).
table6:
  source: "Table 6 (section 6.3): average number of blocks placed; A / B = team sizes 50 / 100"
  team_sizes: [50, 100]
  columns:
    cone: "Fittest CONE Evolved Team"
    cone_lesioned: "Lesioned CONE Evolved Team"
    ccga: "Fittest CCGA Evolved Team"
    mesp: "Fittest MESP Evolved Team"
  rows:
    "1":  {cone: [8, 7],   cone_lesioned: [5, 5],   ccga: [9, 9],   mesp: [8, 7]}
    "2":  {cone: [18, 18], cone_lesioned: [9, 10],  ccga: [17, 19], mesp: [16, 18]}
    "3":  {cone: [28, 26], cone_lesioned: [17, 20], ccga: [26, 27], mesp: [27, 25]}
    "4":  {cone: [35, 39], cone_lesioned: [22, 23], ccga: [28, 29], mesp: [26, 28]}
    "5":  {cone: [46, 48], cone_lesioned: [26, 27], ccga: [40, 41], mesp: [38, 39]}
    "6":  {cone: [55, 58], cone_lesioned: [31, 34], ccga: [42, 46], mesp: [45, 44]}
    "7":  {cone: [63, 68], cone_lesioned: [35, 32], ccga: [47, 50], mesp: [49, 49]}
    "8":  {cone: [69, 77], cone_lesioned: [36, 40], ccga: [49, 49], mesp: [47, 52]}
    "9":  {cone: [70, 86], cone_lesioned: [39, 41], ccga: [51, 52], mesp: [52, 53]}
    "10": {cone: [68, 95], cone_lesioned: [40, 45], ccga: [50, 52], mesp: [51, 51]}

# Section 5.2: fraction of the fittest teams in which a specialization emerged (environments 4-10;
# none emerged in environments 1-3). Constructor/idle for CCGA and MESP is plain idling (5.2.3).
specializations:
  source: "Sections 5.2.1-5.2.3 and 6.1 (approximate percentages in the text)"
  cone: {constructor: 0.40, constructor_block_dropping: 0.25, constructor_idle: 0.50}
  ccga: {constructor: 0.0, constructor_idle: 0.35}
  mesp: {constructor: 0.0, constructor_idle: 0.55}

# The paper's findings the report checks ours against.
findings:
  methods_4_10: "CONE teams place significantly more blocks than CCGA and MESP teams in environments 4-10, both team sizes (5.1)"
  methods_1_3: "Environments 1-3: no significant advantage for CONE; CCGA/MESP comparable (5.1, Table 6)"
  lesion: "Replacing the constructors by heuristic controllers significantly reduces task performance (6.2, Table 6)"
  ablation: "CONE-1/2/3 perform significantly below CONE in environments 4-10, comparable to it in 1-3, and comparable to CCGA/MESP everywhere (6.3)"
  specialization: "No specialization in environments 1-3; in 4-10 CONE evolves constructors (~40% of teams), constructor/block dropping (~25%) and constructor/idle (~50%); CCGA/MESP never evolve constructors, but idle (~35% / ~55%) (5.2, 6.1)"
  normality: "Kolmogorov-Smirnov: all data sets normal (5)"
