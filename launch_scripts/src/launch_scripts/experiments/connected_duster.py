"""connected_duster: the deformable tool (a second stick on a flexible joint).

The stage-1 model (trained with the normal duster only) drives the duster task while the PR2
holds the connected duster; p starts at the centre of the PB table, and has to absorb a tool
it was never trained on. (The stage-2 model, fine-tuned on the real profile, is not used: its
1500 samples from a narrower box leave it poor over the task's region.) The
control error |true tip - target| is measured at first, once adapted (>= 20 samples), right
after a push that makes the grasp slip, and once re-adapted (>= 20 samples after the push).
The paper (real PR2): about 890 -> 160 mm, then 450 -> 190 mm after the push. Target: adapted
at most 50 mm.
"""
import os

import numpy as np
import rospy
from geometry_msgs.msg import Vector3

from tbnpb_msgs.srv import ApplyDisturbance

from . import common, plots

TITLE = 'connected_duster: adapting to a deformable tool, and to a push'
PAPER = {'initial': 890.0, 'adapted': 160.0, 'pushed': 450.0, 'readapted': 190.0}
TARGET_ADAPTED = 50.0  # [mm]


def graph_args(args, profile):
    return dict(model_path=common.model_path(profile, 'sim'), profile='sim', tool_type='connected', l_tool=0.5,
                phi_tool=0.5236, seed=args.seed)


def run(session, args, out):
    targets = session.targets(cycles=1)
    after = 5 if args.quick else 12  # targets measured once 20 samples were collected in a phase
    rows = []  # (t, error, phase, samples since the phase began)
    push = None
    k = 0
    for phase in ('adapt', 'pushed'):
        n_phase = session.collected
        if phase == 'pushed':
            res = rospy.ServiceProxy('/pr2_sim/apply_disturbance', ApplyDisturbance)(
                force=Vector3(0, 0, -8.0), frame_id='r_gripper_tool_frame', duration=0.1)
            push = res.message
        while (sum(1 for r in rows if r[2] == phase and r[3] >= 20) < after and k < 20 * len(targets)
               and not rospy.is_shutdown()):
            state, res, err = session.reach(targets[k % len(targets)])
            k += 1
            if err is not None:
                rows.append((rospy.Time.now().to_sec(), err, phase, session.collected - n_phase))
    session.states.write_csv(os.path.join(out, 'grasping_state.csv'))

    def write(f):
        f.write('index,t,error_m,phase,samples\n')
        for i, r in enumerate(rows):
            f.write('%d,%.3f,%.5f,%s,%d\n' % (i, r[0], r[1], r[2], r[3]))
    common.write_atomically(os.path.join(out, 'control_error.csv'), write)
    plots.control_errors({'connected duster': rows}, os.path.join(out, 'control_error.png'),
                         [(0, 'adapting'), (sum(1 for r in rows if r[2] == 'adapt'), 'pushed')])

    def mean_mm(sel):
        v = [r[1] for r in rows if sel(r)]
        return 1000 * float(np.mean(v)) if v else float('nan')
    first_pushed = next((r for r in rows if r[2] == 'pushed'), None)
    fig = dict(initial=1000 * rows[0][1] if rows else float('nan'),
               adapted=mean_mm(lambda r: r[2] == 'adapt' and r[3] >= 20),
               pushed=1000 * first_pushed[1] if first_pushed else float('nan'),
               readapted=mean_mm(lambda r: r[2] == 'pushed' and r[3] >= 20))
    ok = fig['adapted'] <= TARGET_ADAPTED
    text = '| | ours | paper (real PR2) | target |\n|---|---|---|---|\n'
    for k, name in (('initial', 'initial control error'), ('adapted', 'adapted (mean, >= 20 samples)'),
                    ('pushed', 'right after the push'), ('readapted', 're-adapted (mean, >= 20 samples)')):
        tgt = '<= %.0f mm: %s' % (TARGET_ADAPTED, common.verdict(ok)) if k == 'adapted' else ''
        text += '| %s | %.1f mm | about %.0f mm | %s |\n' % (name, fig[k], PAPER[k], tgt)
    text += '\nThe push: %s.\n\n![control error](control_error.png)\n' % (push or 'not applied')
    return ok, text
