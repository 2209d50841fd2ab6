"""The report of an experiment grid (sections 5 and 6): Figures 6-9, Table 6 beside the paper's,
the significance table, normality, the specialization fractions and the paper's findings
checked one by one.

    gacc report runs/local/results.csv --out docs/results

Reads the tidy results.csv of gacc_ros.experiment.grid (and grid.json beside it, for the scale),
or a grid's kept results folder (grid key `results`: runs/*/env*/team*/run*/rows.csv, each
run's rows read and checked, whatever runs are there so far). A partial grid is reported as it
stands: cells with fewer runs than grid.json plans are listed as incomplete.
Writes, in OUT: report.md, table6.md/.csv, significance.md/.csv, normality.csv,
specialization.md/.csv, figure6-7_methods_team<N>.png, figure8-9_ablations_team<N>.png,
figure_specialization.png, and (with a benchmark file) the projection of the paper's grid.

Unit of analysis: one data set is one (method, lesioned, environment, team size); its values
are the runs' mean test-phase performances (the unit the paper's 20 runs give: "task
performance was calculated over 100 lifetimes and 20 simulation runs"). The same tests over
all test lifetimes pooled (n = runs x lifetimes, lifetimes of one team are not independent
samples of the method) are in significance.csv with unit = lifetime. Beside every unpaired
test, the paired one (stats.paired_ttest): runs matched by run seed (a paired grid gives every
method of a cell the same seeds and test layouts; a per-method grid has no pairs but the
lesion's), lifetimes by (run seed, lifetime).
"""
