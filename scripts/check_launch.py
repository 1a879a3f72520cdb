#!/usr/bin/env python3
"""Parses every launch file with roslaunch's own loader (no master, no drivers needed: arguments,
includes, node command lines, remaps and parameters are resolved as `roslaunch` resolves them) and
checks what the vehicle and replay launches start, the image_pipeline remaps and the rviz config
built from launch arguments. Run by ctest (launch_files) with the package on ROS_PACKAGE_PATH."""
import os
import subprocess
import sys

import yaml

import roslaunch.config
import roslaunch.xmlloader
import rospkg

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LAUNCH = os.path.join(rospkg.RosPack().get_path("listereo"), "launch")
failures = []


def load(name, *argv):
    config = roslaunch.config.ROSLaunchConfig()
    try:
        roslaunch.xmlloader.XmlLoader().load(os.path.join(LAUNCH, name), config, argv=list(argv), verbose=False)
    except Exception as e:  # noqa: BLE001 - any loader error is a broken launch file
        failures.append("%s %s: %s" % (name, " ".join(argv), e))
        return {}, {}
    nodes = {n.namespace.rstrip("/") + "/" + n.name: n for n in config.nodes}
    return nodes, {k: p.value for k, p in config.params.items()}


def expect(cond, what):
    if not cond:
        failures.append(what)


def remaps(node):
    return [tuple(r) for r in node.remap_args]


def command(node):
    return "%s %s" % (node.args, " ".join("%s:=%s" % tuple(r) for r in node.remap_args))


# Every launch file loads with its required arguments.
load("listereo.launch")
load("demo.launch", "bag:=/x.bag", "out:=/tmp/x")
load("evaluate.launch", "bag:=/x.bag")
load("train.launch", "bags:=/x.bag")
load("rviz.launch")

# The vehicle: Velodyne driver + pointcloud, a stereo driver, stereo_image_proc's rectification, listereo, rviz.
nodes, params = load("vehicle.launch", "velodyne_calibration:=/x.yaml", "rviz:=true")
for n in ("/vehicle_manager", "/base_to_velodyne", "/base_to_camera", "/velodyne_driver", "/velodyne_transform",
          "/stereo/camera", "/stereo/left_rectify_color", "/stereo/right_rectify_color", "/listereo/dense_depth", "/rviz"):
    expect(n in nodes, "vehicle.launch starts no %s (it starts %s)" % (n, sorted(nodes)))
if nodes:
    expect(nodes["/velodyne_driver"].args.startswith("load velodyne_driver/DriverNodelet"), "velodyne driver nodelet")
    expect(nodes["/velodyne_transform"].args.startswith("load velodyne_pointcloud/TransformNodelet"), "velodyne_pointcloud")
    expect(params.get("/velodyne_transform/calibration") == "/x.yaml", "velodyne calibration parameter")
    expect(nodes["/stereo/camera"].package == "uvc_camera", "stereo camera driver")
    expect(("image_rect", "left/image_rect_color") in remaps(nodes["/stereo/left_rectify_color"]), "left rectify remap")
    dd = command(nodes["/listereo/dense_depth"])
    for text in ("load listereo/DenseDepthNodelet /vehicle_manager", "left/image_rect_color:=/stereo/left/image_rect_color",
                 "right/camera_info:=/stereo/right/camera_info", "velodyne_points:=/velodyne_points"):
        expect(text in dd, "vehicle.launch's listereo: expected '%s' in '%s'" % (text, dd))
    expect("--fixed-frame base_link --ns listereo --left-image /stereo/left/image_rect_color "
           "--velodyne-points /velodyne_points" in nodes["/rviz"].args, "vehicle rviz arguments: " + nodes["/rviz"].args)
# driver:=false: neither driver (Debian packages neither), the rest as with them.
nodes, _ = load("vehicle.launch", "driver:=false")
for n in ("/stereo/camera", "/velodyne_driver", "/velodyne_transform"):
    expect(n not in nodes, "vehicle.launch driver:=false still starts %s" % n)
for n in ("/vehicle_manager", "/base_to_velodyne", "/base_to_camera", "/stereo/left_rectify_color", "/listereo/dense_depth"):
    expect(n in nodes, "vehicle.launch driver:=false starts no %s" % n)
nodes, _ = load("vehicle.launch", "velodyne_calibration:=/x.yaml", "camera_driver:=false")
expect("/stereo/camera" not in nodes and "/velodyne_driver" in nodes, "vehicle.launch camera_driver:=false")

# image_pipeline's output names on request.
nodes, _ = load("listereo.launch", "image_pipeline_names:=true")
if nodes:
    r = remaps(nodes["/listereo/dense_depth"])
    expect(("points", "points2") in r and ("depth/image", "depth_registered/image_rect") in r,
           "image_pipeline_names remaps: %s" % r)
nodes, _ = load("listereo.launch")
expect(nodes and ("points", "points2") not in remaps(nodes["/listereo/dense_depth"]), "points2 remap by default")

# Replay: the player waits for the node and is held at the end, the monitor ends the launch, ExactTime.
nodes, params = load("replay.launch", "bag:=/x.bag", "rviz:=true")
if nodes:
    player = nodes["/player"].args
    expect("--keep-alive --wait-for-subscribers" in player, "replay player: " + player)
    expect("--topics /tf_static /kitti/camera_color_left/image_raw /kitti/camera_color_left/camera_info "
           "/kitti/camera_color_right/image_raw /kitti/camera_color_right/camera_info /kitti/velo/pointcloud" in player,
           "replay topics: " + player)
    expect(nodes["/player"].required is False, "the player must not end the launch")
    # With rviz the launch stays up until the user closes rviz: no monitor to end it after the last frame.
    expect("/replay_monitor" not in nodes, "replay.launch rviz:=true: the monitor would close rviz after the bag")
    expect(nodes["/rviz"].required, "replay.launch rviz:=true: closing rviz must end the launch")
    expect(params.get("/listereo/dense_depth/approximate_sync") is False, "replay.launch: ExactTime by default")
    expect("--fixed-frame velo_link" in nodes["/rviz"].args, "replay rviz: " + nodes["/rviz"].args)
nodes, _ = load("replay.launch", "bag:=/x.bag")
expect(nodes and "/replay_monitor" in nodes and nodes["/replay_monitor"].required, "replay.launch: no required monitor")
nodes, _ = load("replay.launch", "bag:=/x.bag", "rviz:=true", "monitor:=true")
expect(nodes and "/replay_monitor" in nodes and not nodes["/rviz"].required, "replay.launch rviz:=true monitor:=true")
nodes, _ = load("replay.launch", "bag:=/x.bag", "loop:=true")
expect(nodes and "/replay_monitor" not in nodes and "--loop" in nodes["/player"].args, "replay.launch loop:=true")
nodes, _ = load("replay.launch", "bag:=/x.bag", "lidar_input:=sparse_depth", "extra_topics:=/gt")
expect(nodes and nodes["/player"].args.endswith("/kitti/camera_color_left/depth_sparse /gt"), "sparse-depth replay topics")
# The newer kitti2bag layout, by one argument.
nodes, _ = load("replay.launch", "bag:=/x.bag", "layout:=camera_color")
if nodes:
    expect("/kitti/camera_color/left/image_rect_color /kitti/camera_color/left/camera_info "
           "/kitti/camera_color/right/image_rect_color /kitti/camera_color/right/camera_info" in nodes["/player"].args,
           "layout:=camera_color player: " + nodes["/player"].args)
    expect(("left/image_rect_color", "/kitti/camera_color/left/image_rect_color")
           in remaps(nodes["/listereo/dense_depth"]), "layout:=camera_color node remaps")

# Every node parameter is a launch argument of every launch file that starts the nodelet, and reaches it:
# roslaunch ignores an argument no file declares (`replay.launch mask_above_scan:=true` once left it false).
# The parameters are those of the node's schema (src/nodelets/node_schema.cpp) as rendered into the params
# files (ctest parameter_files checks they are its rendering), so one added there without its launch
# argument fails here. Without the arguments, the params files' values hold.
YAML_DEFAULTS = {}
for f in ("pipeline.yaml", "listereo.yaml"):
    YAML_DEFAULTS.update(yaml.safe_load(open(os.path.join(ROOT, "config", f))) or {})


def node_parameters():
    """name -> Python type, from the params files' values (the schema's defaults)."""
    return {k: type(v) for k, v in YAML_DEFAULTS.items()}


PARAMS = node_parameters()
expect(len(PARAMS) >= 30 and "mask_above_scan" in PARAMS and "queue_size" in PARAMS and "model" in PARAMS,
       "the node's parameters were not found in config/listereo.yaml / pipeline.yaml: %s" % sorted(PARAMS))


def test_value(name, kind):
    """A value unlike the default, as text for the command line and as the node must get it."""
    if kind is bool:
        v = not YAML_DEFAULTS.get(name, False)
        return str(v).lower(), v
    if kind is int:
        return "7", 7
    if kind is float:
        return "12.5", 12.5
    return "/tmp/given_" + name, "/tmp/given_" + name


def declared_args(name):
    import xml.etree.ElementTree as ET
    return {a.get("name"): a.get("default") for a in ET.parse(os.path.join(LAUNCH, name)).getroot().findall("arg")}


pipeline_file = os.path.join(os.environ.get("TMPDIR", "/tmp"), "check_launch_pipeline_%d.yaml" % os.getpid())
with open(pipeline_file, "w") as f:
    f.write("queue_size: 99\n")
starters = (("listereo.launch", []), ("replay.launch", ["bag:=/x.bag"]), ("evaluate.launch", ["bag:=/x.bag"]),
            ("demo.launch", ["bag:=/x.bag", "out:=/tmp/x"]), ("vehicle.launch", ["velodyne_calibration:=/x.yaml"]))
for name, required in starters:
    args = declared_args(name)
    for k in sorted(set(PARAMS) | {"params", "pipeline", "image_pipeline_names"}):
        expect(k in args, "%s declares no argument %s (roslaunch would ignore %s:=...)" % (name, k, k))
    given = {k: test_value(k, kind) for k, kind in PARAMS.items() if k in args}
    _, params = load(name, *(required + ["%s:=%s" % (k, text) for k, (text, _) in given.items()]))
    for k, (_, want) in given.items():
        got = params.get("/listereo/dense_depth/" + k)
        expect(got == want and type(got) is type(want),
               "%s %s:=%s: /listereo/dense_depth/%s is %r, expected %r" % (name, k, given[k][0], k, got, want))
    _, params = load(name, *required)
    for k in PARAMS:
        if k in YAML_DEFAULTS and args.get(k) == "":
            got = params.get("/listereo/dense_depth/" + k)
            expect(got == YAML_DEFAULTS[k], "%s without %s:=: /listereo/dense_depth/%s is %r, the params files say %r"
                   % (name, k, k, got, YAML_DEFAULTS[k]))
    _, params = load(name, *(required + ["pipeline:=" + pipeline_file]))
    expect(params.get("/listereo/dense_depth/queue_size") == 99, "%s pipeline:=FILE does not reach the node" % name)
    nodes, _ = load(name, *(required + ["image_pipeline_names:=true"]))
    expect(nodes and ("points", "points2") in remaps(nodes["/listereo/dense_depth"]),
           "%s image_pipeline_names:=true does not reach the node" % name)
os.remove(pipeline_file)

# profile:=accurate|fast picks the node's model (README, node section) unless model:= names one; another value fails.
MODELS = os.path.join(rospkg.RosPack().get_path("listereo"), "models")
for name, required in starters:
    for argv, want in (([], "listereo_lite.pt"), (["profile:=accurate"], "listereo_lite.pt"),
                       (["profile:=fast"], "listereo_fast.pt"), (["profile:=fast", "model:=/x/given.pt"], "/x/given.pt")):
        _, params = load(name, *(required + argv))
        got = params.get("/listereo/dense_depth/model")
        want_path = want if want.startswith("/") else os.path.join(MODELS, want)
        expect(got is not None and os.path.normpath(got) == want_path,
               "%s %s: /listereo/dense_depth/model is %r, expected %r" % (name, " ".join(argv), got, want_path))
    before = len(failures)
    load(name, *(required + ["profile:=bogus"]))
    expect(len(failures) > before, "%s profile:=bogus loads (it must fail)" % name)
    del failures[before:before + 1]  # the expected loader error
# The online evaluator scores the model the node runs.
_, params = load("evaluate.launch", "bag:=/x.bag", "profile:=fast")
expect(params.get("/evaluator/method") == "listereo:" + os.path.join(MODELS, "listereo_fast.pt"),
       "evaluate.launch profile:=fast: the evaluator's method is %r" % params.get("/evaluator/method"))

# rviz follows the launch arguments (topics, the nodelet's namespace, the fixed frame).
text = subprocess.run([os.path.join(ROOT, "nodes", "listereo_rviz"), "--print", "--config",
                       os.path.join(ROOT, "config", "listereo.rviz"), "--fixed-frame", "base_link", "--ns", "car/listereo",
                       "--left-image", "/stereo/left/image_rect_color", "--velodyne-points", "/velodyne_points"],
                      check=True, capture_output=True, text=True).stdout
for t in ("Fixed Frame: base_link", "Topic: /car/listereo/points", "Image Topic: /car/listereo/depth/image",
          "Image Topic: /stereo/left/image_rect_color", "Topic: /velodyne_points"):
    expect(t in text, "rviz config lacks '%s'" % t)
expect("/kitti/" not in text and "velo_link" not in text, "the rviz config still names a /kitti topic or velo_link")

for f in failures:
    print("check_launch: " + f, file=sys.stderr)
if not failures:
    print("check_launch: all launch files load; vehicle, replay, rviz and remaps as expected")
sys.exit(1 if failures else 0)
