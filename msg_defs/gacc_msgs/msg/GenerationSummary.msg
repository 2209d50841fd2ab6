# Progress of one generation of a run (paper 2, 4.4).
string method              # "cone", "mesp", "ccga", or a CONE ablation
string env                 # environment name
uint32 generation          # generation number (1 = first)
float64 best_fitness       # best team fitness this generation
float64 mean_fitness       # mean team fitness this generation
float64 best_fitness_so_far  # best team fitness over all generations up to this one
float64 gst                # genetic similarity threshold in force (CONE; 0 otherwise)
float64 sst                # specialization similarity threshold in force (CONE; 0 otherwise)
uint32 recombinations_between  # sub-population pairs recombined across populations (CONE)
uint32 recombinations_within   # sub-populations recombined within themselves
uint32 evaluations         # lifetimes evaluated this generation
float64 elapsed            # wall time of the generation, seconds
