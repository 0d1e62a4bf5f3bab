# The regression suite: four 30 s es-sim replay twins (recorded motion; analytic without ../shared) with their Table 2 settings, one per scene type.
# Kept small so the gate costs a few minutes on 2 cores (12 runs of 30 s twins). scripts/regression.sh runs it against
# baseline.json.
sequences: [poster_6dof, boxes_6dof, shapes_6dof, dynamic_6dof]
source: sim
sim: {duration_s: 30}
metric: mean_position_error_pct
# Three draws of each (the frame clock moved by 0, 1/3 and 2/3 of a frame period): the gate compares
# each twin's median with the baseline's interval of the median, not one draw of a chaotic process.
draws: 3
