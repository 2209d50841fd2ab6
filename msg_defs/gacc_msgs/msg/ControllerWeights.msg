# The weights (genotype) of one robot's controller (docs/architecture.md, "Genotypes").
# For CONE and MESP, shape = [H, 24]: per hidden neuron 20 input weights (IR 0-7, light 0-7,
# previous hidden 0-3) then 4 output weights (MO-0..MO-3). For CCGA, shape = [96] (flattened).
string method              # method that produced it: "cone", "mesp", "ccga", "heuristic", ...
uint32 robot_id            # robot index in the team this controller drives, 0..n-1
uint32 generation          # generation it was taken from (1 = first; 0 when not from evolution)
uint32[] shape             # array shape; product(shape) == len(data)
float64[] data             # weights, row-major (C order), genes in [-1, 1]
