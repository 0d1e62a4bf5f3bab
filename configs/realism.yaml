# The cases of es-realism (lib/realism): real DAVIS240C windows of the shared data
# (ecd_event_samples/<sample>/events.txt, recording seconds) beside the twin of the same scene at
# the same instant. Twin time = recording time + recording_to_twin_s: the replay's 0 is the first
# ground-truth pose, which is 0.025516 s into the boxes_translation recording
# (absolute = recording + 1468940957.429378, first pose 1468940957.454894) and about 0.025 s into
# shapes_translation (shared/README.md). The rotation recordings have no ground truth here: their
# windows are compared with the 6-DOF twin of the same scene at the same recording time, without targets.
# (The poster's is held to rate, events per active pixel, active fraction and region size by
# RealismReport.PosterTwinFiresAsDenselyAsTheRealPoster: both move fast enough there that 10,000
# events span under 2 ms, and DEVELOPERS.md, "The poster's contrast", says why that one. The desk's
# is held to region size >= 0.5 and to events per active pixel and active fraction by
# RealismReport.DeskTwinShowsTheRealDynamicWindowsPlainWall: DEVELOPERS.md, "The desk's wall and top".)
window_events: 10000
span_s: 0.5
target: [0.75, 1.33]
cases:
  - {sample: boxes_translation, twin: sim/boxes_translation.yaml, sequence: boxes_translation, recording_to_twin_s: -0.025516, targets: true}
  - {sample: shapes_translation, twin: sim/shapes_translation.yaml, sequence: shapes_translation, recording_to_twin_s: -0.025, targets: true}
  - {sample: boxes_rotation, twin: sim/boxes_6dof.yaml, sequence: boxes_6dof}
  - {sample: poster_rotation, twin: sim/poster_6dof.yaml, sequence: poster_6dof}
  - {sample: dynamic_rotation, twin: sim/dynamic_6dof.yaml, sequence: dynamic_6dof}
  - {sample: shapes_rotation, twin: sim/shapes_6dof.yaml, sequence: shapes_6dof}
