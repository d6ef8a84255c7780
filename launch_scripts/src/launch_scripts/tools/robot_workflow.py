"""The paper's real-robot workflow at full size on the simulator behind a robot's interface.

What a PR2 owner does, with the simulator standing in for the robot (tbnpb_sim's pr2_sim.launch
interface:=robot, the real profile: its services and ground truth under /simulator/) and
test_operator for the person who regrasps the tool:

1. the stage-2 collection through pr2_collect_data.launch interface:=robot: the six states of
   launch_scripts/train_models' stage 2 x 250 postures of the duster motion (3 reference points,
   seed 2), planned with models/stage1.tbnpb; resumed where an earlier run stopped;
2. the fine-tune with train_models' stage-2 recipe (100 epochs of the PB table, then 100 of both,
   batch 30) -> OUT/models/stage2.tbnpb;
3. the latencies at real time: pr2_robot.launch with that model and the duster task for
   --latency-seconds, measuring on the wall clock: a camera frame (stamped when sent) to
   /tool_tip/measured, the measured tip to the updated p (/tbnpb/grasping_state, stamped with the
   tip), a target of the duster task to the first trajectory on /r_arm_controller/command, and
   the camera's, perception's and the joint states' rates;
4. real_duster (launch_scripts experiment, in lock step) with that model, beside the same
   experiment with the simulator-path stage-2 model (models/stage2.tbnpb), unless --no-real-duster;
   and (after 1) the collection against the simulator path's (data/stage2.csv), each sample with
   the nearest posture of its state there (collection.paired_difference): the same recipe plans
   the same postures, so the two should pair up.

Writes OUT/summary.md and OUT/summary.json (default results/robot_workflow/). Each step runs on
a ROS master of its own. The models come from launch_scripts/train_models (run first if
missing).

  rosrun launch_scripts robot_workflow [--out DIR] [--samples N] [--states LIST] [--no-real-duster]
"""
import argparse
import json
import os
import re
import shutil
import socket
import subprocess
import sys
import threading
import time

STAGE2_STATES = 'l300_phi0,l300_phi30,l300_phi60,l700_phi0,l700_phi30,l700_phi60'
FINE_TUNE = ['--epochs', '200', '--pb-only-epochs', '100', '--batch', '30', '--seed', '1']  # train_models' stage 2


def repo_root():
    here = os.path.dirname(__file__)  # launch_scripts/src/launch_scripts/tools
    return os.environ.get('TBNPB_ROOT') or os.path.abspath(os.path.join(here, '..', '..', '..', '..'))


def free_port():
    s = socket.socket()
    s.bind(('127.0.0.1', 0))
    port = s.getsockname()[1]
    s.close()
    return port


class Master:
    """A roscore of our own with the simulator behind the robot interface and the test operator."""

    def __init__(self, log_dir, name):
        self.port = free_port()
        self.env = dict(os.environ, ROS_MASTER_URI='http://127.0.0.1:%d' % self.port, ROS_IP='127.0.0.1')
        self.logs = [open(os.path.join(log_dir, '%s.%s.log' % (name, part)), 'w') for part in ('roscore', 'robot')]
        self.procs = [subprocess.Popen(['roscore', '-p', str(self.port)], env=self.env, stdout=self.logs[0],
                                       stderr=subprocess.STDOUT)]
        time.sleep(3)
        self.procs.append(subprocess.Popen(
            ['roslaunch', '--skip-log-check', 'launch_scripts', 'pr2_robot_sim.launch'], env=self.env,
            stdout=self.logs[1], stderr=subprocess.STDOUT))

    def run(self, cmd, log, timeout=None):
        with open(log, 'w') as out:
            return subprocess.run(cmd, env=self.env, stdout=out, stderr=subprocess.STDOUT, timeout=timeout).returncode

    def popen(self, cmd, log):
        return subprocess.Popen(cmd, env=self.env, stdout=open(log, 'w'), stderr=subprocess.STDOUT)

    def close(self):
        for p in reversed(self.procs):
            p.terminate()
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()
        for f in self.logs:
            f.close()


def collect(args, out, models):
    csv, bag = os.path.join(out, 'stage2_robot.csv'), os.path.join(out, 'stage2_robot.bag')
    log = os.path.join(out, 'collect.log')
    m = Master(out, 'collect')
    try:
        t0 = time.monotonic()
        m.run(['roslaunch', '--skip-log-check', 'launch_scripts', 'pr2_collect_data.launch', 'interface:=robot',
               'out_csv:=' + csv, 'out_bag:=' + bag, 'states:=' + args.states, 'samples_per_state:=%d' % args.samples,
               'plan_model_path:=' + os.path.join(models, 'stage1.tbnpb'), 'references:=3', 'seed:=2'], log)
        wall = time.monotonic() - t0
    finally:
        m.close()
    text = open(log).read()
    line = re.findall(r'collect_data: (\d+) samples in .* on the robot; postures skipped: ([^;]*); ([0-9.]+) samples a '
                      r'minute, ([0-9.]+) s a posture', text)
    if not os.path.exists(bag) or not line:
        sys.exit('robot_workflow: the collection did not finish (log: %s):\n%s' % (log, text[-3000:]))
    n, skipped, per_minute, per_posture = line[-1]
    skips = {k.strip().rsplit(' ', 1)[0]: int(k.strip().rsplit(' ', 1)[1]) for k in skipped.split(',')}
    return dict(bag=bag, csv=csv, samples=int(n), wall_s=wall, samples_per_minute=float(per_minute),
                seconds_per_posture=float(per_posture), skipped=skips,
                skipped_share=sum(skips.values()) / max(sum(skips.values()) + int(n), 1))


def fine_tune(out, models, bag):
    os.makedirs(os.path.join(out, 'models'), exist_ok=True)
    tuned = os.path.join(out, 'models', 'stage2.tbnpb')
    shutil.copyfile(os.path.join(models, 'stage1.tbnpb'), os.path.join(out, 'models', 'stage1.tbnpb'))
    log = os.path.join(out, 'train.log')
    with open(log, 'w') as f:
        rc = subprocess.run(['rosrun', 'tbnpb_learning', 'train', '--quiet', '--out', tuned, '--data', bag,
                             '--fine-tune-from', os.path.join(models, 'stage1.tbnpb')] + FINE_TUNE,
                            stdout=f, stderr=subprocess.STDOUT).returncode
    text = open(log).read()
    err = re.findall(r'mean training error ([0-9.]+) mm', text)
    if rc != 0 or not err:
        sys.exit('robot_workflow: the fine-tune failed (log: %s)' % log)
    return dict(model=tuned, training_error_mm=float(err[-1]))


def median(xs):
    xs = sorted(xs)
    return xs[len(xs) // 2] if xs else float('nan')


def latencies(out, model, seconds):
    """The graph at real time on the robot interface: latencies and rates on the wall clock."""
    m = Master(out, 'latency')
    graph = None
    try:
        os.environ['ROS_MASTER_URI'] = m.env['ROS_MASTER_URI']
        os.environ['ROS_IP'] = '127.0.0.1'
        import rospy
        from geometry_msgs.msg import PointStamped
        from sensor_msgs.msg import JointState, PointCloud2
        from tbnpb_msgs.msg import GraspingState
        from trajectory_msgs.msg import JointTrajectory
        lock = threading.Lock()
        rec = dict(cloud=0, joints=0, tip_lat=[], tips={}, p_lat=[], targets=[], commands=[])

        def on_cloud(_msg):
            with lock:
                rec['cloud'] += 1

        def on_joints(_msg):
            with lock:
                rec['joints'] += 1

        def on_tip(msg):
            now = time.time()
            with lock:
                rec['tip_lat'].append(now - msg.header.stamp.to_sec())
                rec['tips'][msg.header.stamp.to_nsec()] = now

        def on_state(msg):
            now = time.time()
            with lock:
                t = rec['tips'].get(msg.header.stamp.to_nsec())
                if t is not None:
                    rec['p_lat'].append(now - t)

        def on_target(msg):
            with lock:
                rec['targets'].append(msg.header.stamp.to_sec())

        def on_command(msg):
            if msg.points:
                with lock:
                    rec['commands'].append(time.time())

        rospy.init_node('robot_workflow_latency', anonymous=True, disable_signals=True)
        rospy.Subscriber('/kinect_head/depth_registered/points', PointCloud2, on_cloud, queue_size=2)
        rospy.Subscriber('/joint_states', JointState, on_joints, queue_size=50)
        rospy.Subscriber('/tool_tip/measured', PointStamped, on_tip, queue_size=50)
        rospy.Subscriber('/tbnpb/grasping_state', GraspingState, on_state, queue_size=50)
        rospy.Subscriber('/duster_task/target', PointStamped, on_target, queue_size=10)
        rospy.Subscriber('/r_arm_controller/command', JointTrajectory, on_command, queue_size=10)
        graph = m.popen(['roslaunch', '--skip-log-check', 'launch_scripts', 'pr2_robot.launch',
                         'model_path:=' + model, 'initial_label:=l300_phi30', 'duster_task:=true'],
                        os.path.join(out, 'latency.graph.log'))
        time.sleep(20)  # the nodes up, the first goal sent
        with lock:
            base = dict(cloud=rec['cloud'], joints=rec['joints'], tips=len(rec['tip_lat']))
        t0 = time.monotonic()
        time.sleep(seconds)
        wall = time.monotonic() - t0
        with lock:
            goal_lat = []
            for t in rec['targets']:
                later = [c for c in rec['commands'] if c >= t]
                if later:
                    goal_lat.append(min(later) - t)
            res = dict(seconds=wall, camera_hz=(rec['cloud'] - base['cloud']) / wall,
                       joint_states_hz=(rec['joints'] - base['joints']) / wall,
                       tips_hz=(len(rec['tip_lat']) - base['tips']) / wall,
                       frame_to_tip_ms=1000 * median(rec['tip_lat']),
                       frame_to_tip_p95_ms=1000 * sorted(rec['tip_lat'])[int(0.95 * len(rec['tip_lat']))]
                       if rec['tip_lat'] else float('nan'),
                       tip_to_p_ms=1000 * median(rec['p_lat']), p_updates=len(rec['p_lat']),
                       goal_to_trajectory_ms=1000 * median(goal_lat), goals=len(goal_lat))
        rospy.signal_shutdown('done')
        return res
    finally:
        if graph:
            graph.terminate()
            graph.wait(timeout=60)
        m.close()


def real_duster(out, models_dir, tag):
    dest = os.path.join(out, 'real_duster_%s' % tag)
    env = dict(os.environ, TBNPB_MODELS=models_dir)
    with open(os.path.join(out, 'real_duster_%s.log' % tag), 'w') as f:
        rc = subprocess.run(['rosrun', 'launch_scripts', 'experiment', 'real_duster', '--out', dest], env=env,
                            stdout=f, stderr=subprocess.STDOUT).returncode
    path = os.path.join(dest, 'summary.json')
    if rc != 0 or not os.path.exists(path):
        return None
    return json.load(open(path))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--out', default=os.path.join(os.environ.get('TBNPB_RESULTS', os.path.join(repo_root(), 'results')),
                                                  'robot_workflow'))
    ap.add_argument('--states', default=STAGE2_STATES)
    ap.add_argument('--samples', type=int, default=250, help='per state (default 250, the stage-2 size)')
    ap.add_argument('--latency-seconds', type=float, default=60.0)
    ap.add_argument('--no-real-duster', action='store_true')
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    root = repo_root()
    models = os.environ.get('TBNPB_MODELS', os.path.join(root, 'models'))
    # stage 1 plans the postures; real_duster compares with the simulator-path stage 2 (both cached)
    if not args.no_real_duster:
        subprocess.run([os.path.join(root, 'launch_scripts', 'train_models')], check=True)
    elif not os.path.exists(os.path.join(models, 'stage1.tbnpb')):
        subprocess.run([os.path.join(root, 'launch_scripts', 'train_models'), '--stage1-only'], check=True)
    summary = dict(states=args.states.split(','), samples_per_state=args.samples)

    def save():  # after each step: a run stopped later keeps what it measured
        with open(os.path.join(args.out, 'summary.json'), 'w') as f:
            json.dump(summary, f, indent=1, sort_keys=True)
        write_markdown(args.out, summary)

    print('[robot_workflow] collecting on the robot interface -> %s' % args.out, flush=True)
    summary['collection'] = collect(args, args.out, models)
    print('[robot_workflow] %s' % summary['collection'], flush=True)
    sim_csv = os.path.join(os.environ.get('TBNPB_DATA', os.path.join(root, 'data')), 'stage2.csv')
    if os.path.exists(sim_csv) and not args.no_real_duster:
        summary['paired'] = paired(summary['collection']['csv'], sim_csv)
        print('[robot_workflow] paired with the simulator path: %s' % summary['paired'], flush=True)
    summary['fine_tune'] = fine_tune(args.out, models, summary['collection']['bag'])
    print('[robot_workflow] fine-tuned: %s' % summary['fine_tune'], flush=True)
    save()
    summary['latency'] = latencies(args.out, summary['fine_tune']['model'], args.latency_seconds)
    print('[robot_workflow] latencies: %s' % summary['latency'], flush=True)
    save()
    if not args.no_real_duster:
        summary['real_duster'] = {}
        for tag, where in (('robot_interface', os.path.join(args.out, 'models')), ('simulator_path', models)):
            summary['real_duster'][tag] = real_duster(args.out, where, tag)
            save()
    print('[robot_workflow] wrote %s' % os.path.join(args.out, 'summary.md'))


def paired(robot_csv, sim_csv):
    """The robot-interface collection against the simulator path's of the same recipe
    (train_models' data/stage2.csv), sample by sample (collection.paired_difference)."""
    from launch_scripts import collection
    _, robot = collection.read_complete(robot_csv)
    _, sim = collection.read_complete(sim_csv)
    return dict(collection.paired_difference(robot, sim), simulator_csv=sim_csv)


def write_markdown(out, s):
    c, t, lat = s['collection'], s['fine_tune'], s.get('latency')
    lines = ['# The real-robot workflow on the robot interface', '',
             'Stage 2 on the simulator behind a robot\'s interface (real profile), %d states x %d postures.' % (
                 len(s['states']), s['samples_per_state']), '',
             '| figure | value |', '|---|---|',
             '| collection wall time | %.0f s |' % c['wall_s'],
             '| samples a minute | %.1f |' % c['samples_per_minute'],
             '| seconds a posture (moving, coming to rest) | %.1f |' % c['seconds_per_posture'],
             '| postures skipped | %.1f %% (%s) |' % (100 * c['skipped_share'],
                                                      ', '.join('%s %d' % kv for kv in c['skipped'].items())),
             '| fine-tuned model\'s training error | %.1f mm |' % t['training_error_mm']]
    if lat:
        lines += ['| camera rate | %.1f Hz |' % lat['camera_hz'],
                  '| perceived tips | %.1f Hz |' % lat['tips_hz'],
                  '| joint states | %.1f Hz |' % lat['joint_states_hz'],
                  '| camera frame -> /tool_tip/measured (median, 95 %%) | %.1f, %.1f ms |' % (
                      lat['frame_to_tip_ms'], lat['frame_to_tip_p95_ms']),
                  '| /tool_tip/measured -> updated p (median of %d) | %.1f ms |' % (
                      lat['p_updates'], lat['tip_to_p_ms']),
                  '| goal -> first trajectory (median of %d) | %.1f ms |' % (
                      lat['goals'], lat['goal_to_trajectory_ms'])]
    pr = s.get('paired')
    if pr:
        lines += ['| paired by posture with the simulator path\'s samples: %d pairs, %d unmatched; largest joint '
                  'difference, median | %.4f rad |' % (pr['pairs'], pr.get('unmatched', 0), pr['du_max_rad_median']),
                  '| perceived tips apart: median, 95 %% | %.1f, %.1f mm |' % (
                      1000 * pr['tip_m_median'], 1000 * pr['tip_m_p95']),
                  '| perceived tips apart: mean vector (robot - simulator path) | %s mm |' % ', '.join(
                      '%.1f' % (1000 * v) for v in pr['tip_mean_m'])]
    lines.append('')
    rd = s.get('real_duster')
    if rd:
        lines += ['real_duster (lock step, seed 1), the stage-2 model collected on the robot interface against the '
                  'one collected through the simulator\'s services:', '', '```',
                  json.dumps(rd, indent=1, sort_keys=True)[:6000], '```', '']
    with open(os.path.join(out, 'summary.md'), 'w') as f:
        f.write('\n'.join(lines))


def run():
    """The entry point of scripts/robot_workflow."""
    main()
