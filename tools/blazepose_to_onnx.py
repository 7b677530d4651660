#!/usr/bin/env python3
"""Converts MediaPipe's BlazePose models (TFLite) to ONNX for crates/handstand-pose.

Inputs: the npm package @mediapipe/pose 0.5.1675469404 (Apache-2.0), fetched with
`npm pack` or given with --package. From it: pose_landmark_full.tflite,
pose_landmark_lite.tflite, and the detector pose_detection.tflite, which sits inside the
emscripten file pose_solution_packed_assets.data at the offsets that
pose_solution_packed_assets_loader.js lists. Every input's sha256 is checked below.

Outputs (in --out, default crates/handstand-pose/models): pose_detection.onnx,
pose_landmark_full.onnx, pose_landmark_lite.onnx; their sha256 are pinned below and checked
after writing (--check-only re-converts and compares without writing).

The converter is this file's own: it reads the TFLite flatbuffer with PyPI `tflite` and
writes ONNX (opset 13) with PyPI `onnx`, versions pinned in PINNED. What it does:
- Layout: TFLite is NHWC; the graph here runs NCHW (the convolution layout tract and
  onnxruntime run fastest) with one Transpose after the NHWC input and one before each 4-D
  output, so inputs and outputs keep the TFLite shapes.
- Weights: the models store fp16 weights and DEQUANTIZE them to fp32 at load; here they stay
  fp16 initializers followed by a Cast to float, which tract folds at load. The detector's
  weights are also sparse (DENSIFY, CSR along the input channels): expanded here to dense.
- SAME padding becomes explicit pads (TFLite puts the odd pixel at the end).
- RESIZE_BILINEAR keeps its coordinate rule (align_corners / half_pixel / asymmetric).
- The landmark models' segmentation output (256x256 mask) is dropped with the part of the
  graph that only it uses: handstand does not use it, and it costs time.
- Output is byte for byte reproducible: node and tensor names are derived from TFLite
  indices, no timestamps, fixed ir_version and opset.

Run: python3 tools/blazepose_to_onnx.py [--package mediapipe-pose-0.5.1675469404.tgz]
It creates a venv under target/blazepose-venv with the pinned packages when they are missing.
"""

import argparse
import hashlib
import json
import os
import re
import subprocess
import sys
import tarfile
import tempfile
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
VENV = os.path.join(REPO, "target", "blazepose-venv")
PINNED = [
    "tflite==2.18.0",
    "onnx==1.23.2",
    "numpy==2.4.6",
    "flatbuffers==26.12.11",
    "protobuf==7.37.0",
]

NPM_PACKAGE = "@mediapipe/pose"
NPM_VERSION = "0.5.1675469404"
TGZ_NAME = "mediapipe-pose-0.5.1675469404.tgz"
TGZ_SHA256 = "8bb349a7b3a3ba699df23be804ddd3b3eab810b50b15406894be257859388a84"
INPUT_SHA256 = {
    "package/pose_landmark_full.tflite": "e9a5c5cb17f736fafd4c2ec1da3b3d331d6edbe8a0d32395855aeb2cdfd64b9f",
    "package/pose_landmark_lite.tflite": "f17bfbecadb61c3be1baa8b8d851cc6619c870a87167b32848ad20db306b9d61",
    "package/pose_solution_packed_assets.data": "a63c614bef30d35947f13be361820b1e4e3bec9cfeebf4d11216a18373108e85",
    "package/pose_solution_packed_assets_loader.js": "d7aa29b7d8e11b5c97a58d719e982dd15c2de72995d95112d60492b854840a36",
    # pose_detection.tflite, cut out of the packed assets.
    "pose_detection.tflite": "a63c614bef30d35947f13be361820b1e4e3bec9cfeebf4d11216a18373108e85",
}
OUTPUT_SHA256 = {
    "pose_detection.onnx": "7015c192a616e0482d61066645bffe58454dac5c2f9b56e77d5c4ffc43f1cd60",
    "pose_landmark_full.onnx": "9212105db4324f28161af37bbee230c86af8549b6526418f2cbade42f7a9b261",
    "pose_landmark_lite.onnx": "166340f0671a79686910b1211963b117f7aefd1f286bb04fa6d8f803368310ad",
}
DETECTOR_PATH_IN_PACK = "/third_party/mediapipe/modules/pose_detection/pose_detection.tflite"


def ensure_packages():
    """Re-runs this script in a venv holding PINNED when the running Python lacks them."""
    try:
        import flatbuffers  # noqa: F401
        import numpy  # noqa: F401
        import onnx  # noqa: F401
        import tflite  # noqa: F401
        from importlib.metadata import version

        if all(version(p.split("==")[0]) == p.split("==")[1] for p in PINNED):
            return
    except ImportError:
        pass
    py = os.path.join(VENV, "bin", "python")
    if os.path.abspath(sys.executable) == os.path.abspath(py):
        sys.exit(f"the venv {VENV} does not hold {PINNED}: remove it and run again")
    if not os.path.exists(py):
        subprocess.run([sys.executable, "-m", "venv", VENV], check=True)
    subprocess.run([py, "-m", "pip", "install", "-q", *PINNED], check=True)
    os.execv(py, [py, os.path.abspath(__file__), *sys.argv[1:]])


def sha256(data):
    return hashlib.sha256(data).hexdigest()


def fetch_package(path):
    """Returns {member name: bytes} of the npm package, checked against the pinned sums."""
    if path is None:
        tmp = tempfile.mkdtemp(prefix="mediapipe-pose-")
        subprocess.run(
            ["npm", "pack", f"{NPM_PACKAGE}@{NPM_VERSION}", "--silent"],
            cwd=tmp,
            check=True,
            stdout=subprocess.DEVNULL,
        )
        path = os.path.join(tmp, TGZ_NAME)
    with open(path, "rb") as f:
        got = sha256(f.read())
    if got != TGZ_SHA256:
        sys.exit(f"{path}: sha256 {got}, expected {TGZ_SHA256} ({NPM_PACKAGE}@{NPM_VERSION})")
    files = {}
    with tarfile.open(path) as tar:
        for name in INPUT_SHA256:
            if name.startswith("package/"):
                files[name] = tar.extractfile(name).read()
    for name, data in files.items():
        if sha256(data) != INPUT_SHA256[name]:
            sys.exit(f"{path}:{name}: sha256 {sha256(data)}, expected {INPUT_SHA256[name]}")
    loader = files["package/pose_solution_packed_assets_loader.js"].decode()
    entries = re.findall(
        r'\{"filename": "([^"]+)", "start": (\d+), "end": (\d+)\}', loader
    )
    span = [(int(s), int(e)) for name, s, e in entries if name == DETECTOR_PATH_IN_PACK]
    if len(span) != 1:
        sys.exit(f"{path}: pose_solution_packed_assets_loader.js lists no {DETECTOR_PATH_IN_PACK}")
    start, end = span[0]
    files["pose_detection.tflite"] = files["package/pose_solution_packed_assets.data"][start:end]
    return files, path


class Converter:
    """Translates one TFLite subgraph into an ONNX graph, NCHW inside."""

    ACTIVATIONS = {0: None, 1: "RELU", 2: "RELU_N1_TO_1", 3: "RELU6", 4: "TANH"}

    def __init__(self, model_bytes, label, keep_outputs, output_names, input_name, fp16):
        import numpy as np
        import tflite
        from tflite.BuiltinOperator import BuiltinOperator

        self.np = np
        self.tflite = tflite
        self.label = label
        self.fp16 = fp16
        self.model = tflite.Model.GetRootAsModel(model_bytes, 0)
        if self.model.SubgraphsLength() != 1:
            raise ValueError(f"{label}: {self.model.SubgraphsLength()} subgraphs, expected 1")
        self.g = self.model.Subgraphs(0)
        self.op_names = {v: k for k, v in BuiltinOperator.__dict__.items() if not k.startswith("_")}
        self.nodes = []
        self.inits = {}
        self.names = {}  # tflite tensor index -> (onnx name, layout "nchw" or "plain")
        self.consts = {}  # tflite tensor index -> numpy array (fp16 stays fp16)
        self.keep_outputs = keep_outputs
        self.output_names = output_names
        self.input_name = input_name

    # ---- TFLite access
    def tensor(self, i):
        return self.g.Tensors(i)

    def shape(self, i):
        return [int(d) for d in self.tensor(i).ShapeAsNumpy()]

    def op_name(self, op):
        oc = self.model.OperatorCodes(op.OpcodeIndex())
        return self.op_names[max(oc.BuiltinCode(), oc.DeprecatedBuiltinCode())]

    def options(self, op, cls):
        table = op.BuiltinOptions()
        o = cls()
        o.Init(table.Bytes, table.Pos)
        return o

    def buffer_value(self, i):
        np = self.np
        t = self.tensor(i)
        buf = self.model.Buffers(t.Buffer())
        if buf is None or buf.DataLength() == 0:
            return None
        raw = buf.DataAsNumpy().tobytes()
        dtype = {0: np.float32, 1: np.float16, 2: np.int32, 4: np.int64, 9: np.int8, 3: np.uint8}[
            t.Type()
        ]
        flat = np.frombuffer(raw, dtype=dtype)
        if t.Sparsity() is not None:
            return self.densify(t, flat)
        return flat.reshape(self.shape(i))

    def densify(self, t, values):
        """Expands a TFLite sparse tensor (dense and CSR levels in traversal order) to dense.

        Level k walks dimension traversal_order[k]; a DENSE level of size n maps parent
        position p to p*n + j, a SPARSE_CSR level maps it to the entries
        array_segments[p]..array_segments[p+1] whose coordinates are array_indices; the
        position reached at the last level indexes the stored values.
        """
        np = self.np
        s = t.Sparsity()
        if s.BlockMapLength() != 0:
            raise ValueError(f"{self.label}: {t.Name().decode()}: block-sparse weights are not handled")
        order = list(s.TraversalOrderAsNumpy())
        shape = [int(d) for d in t.ShapeAsNumpy()]
        levels = []
        for k in range(s.DimMetadataLength()):
            dm = s.DimMetadata(k)
            if dm.Format() == 0:
                levels.append(("dense", dm.DenseSize(), None, None))
            else:
                levels.append(("csr", None, self.int_vector(dm, "Segments"), self.int_vector(dm, "Indices")))
        dense = np.zeros(shape, dtype=values.dtype)
        coord = [0] * len(shape)

        def walk(level, pos):
            if level == len(levels):
                dense[tuple(coord)] = values[pos]
                return
            kind, size, seg, idx = levels[level]
            dim = order[level]
            if kind == "dense":
                for j in range(size):
                    coord[dim] = j
                    walk(level + 1, pos * size + j)
            else:
                for e in range(seg[pos], seg[pos + 1]):
                    coord[dim] = int(idx[e])
                    walk(level + 1, e)

        walk(0, 0)
        nnz = int((dense != 0).sum())
        if nnz > len(values):
            raise ValueError(f"{self.label}: {t.Name().decode()}: densify produced too many values")
        return dense

    def int_vector(self, dm, which):
        tfl = self.tflite
        kind = getattr(dm, f"Array{which}Type")()
        table = getattr(dm, f"Array{which}")()
        cls = {1: tfl.Int32Vector, 2: tfl.Uint16Vector, 3: tfl.Uint8Vector}[kind]
        v = cls()
        v.Init(table.Bytes, table.Pos)
        return v.ValuesAsNumpy()

    # ---- ONNX building
    def add_init(self, name, array):
        from onnx import numpy_helper

        if name not in self.inits:
            self.inits[name] = numpy_helper.from_array(array, name)
        return name

    def node(self, op_type, inputs, outputs, name, **attrs):
        from onnx import helper

        self.nodes.append(helper.make_node(op_type, inputs, outputs, name=name, **attrs))

    def weight(self, i, form):
        """The constant tensor i as float, laid out for `form`; fp16 stays fp16 plus a Cast."""
        np = self.np
        v = self.consts[i]
        if form == "conv":  # OHWI -> OIHW
            v = v.transpose(0, 3, 1, 2)
        elif form == "depthwise":  # 1HWC -> C1HW
            v = v.transpose(3, 0, 1, 2)
        elif form == "nchw" and v.ndim == 4:
            v = v.transpose(0, 3, 1, 2)
        elif form == "nchw" and v.ndim == 1:
            v = v.reshape(1, -1, 1, 1)
        v = np.ascontiguousarray(v)
        name = f"c{i}_{form}"
        if v.dtype == np.float16 and self.fp16:
            if name not in self.inits:
                self.add_init(name + "_fp16", v)
                self.node("Cast", [name + "_fp16"], [name], f"cast_c{i}_{form}", to=1)
                self.inits[name] = None  # marks the Cast as emitted
            return name
        return self.add_init(name, v.astype(np.float32))

    def act(self, x, code, idx):
        kind = self.ACTIVATIONS[code]
        if kind is None:
            return x
        y = f"{x}_{kind.lower()}"
        if kind == "RELU":
            self.node("Relu", [x], [y], f"n{idx}_relu")
        elif kind == "TANH":
            self.node("Tanh", [x], [y], f"n{idx}_tanh")
        else:
            lo, hi = (0.0, 6.0) if kind == "RELU6" else (-1.0, 1.0)
            np = self.np
            mn = self.add_init(f"clip_min_{lo:g}", np.array(lo, dtype=np.float32))
            mx = self.add_init(f"clip_max_{hi:g}", np.array(hi, dtype=np.float32))
            self.node("Clip", [x, mn, mx], [y], f"n{idx}_clip")
        return y

    @staticmethod
    def same_pads(in_hw, kernel_hw, stride_hw, dil_hw):
        begin, end = [], []
        for n, k, s, d in zip(in_hw, kernel_hw, stride_hw, dil_hw):
            out = -(-n // s)
            total = max((out - 1) * s + (k - 1) * d + 1 - n, 0)
            begin.append(total // 2)
            end.append(total - total // 2)
        return begin + end

    def act_input(self, i, layout="nchw"):
        """ONNX name of activation tensor i in the requested layout (Transpose if needed)."""
        name, have = self.names[i]
        if have == layout or len(self.shape(i)) != 4:
            return name
        perm = [0, 2, 3, 1] if layout == "plain" else [0, 3, 1, 2]
        out = f"{name}_{layout}"
        if not any(out in n.output for n in self.nodes):
            self.node("Transpose", [name], [out], f"transpose_{name}_{layout}", perm=perm)
        return out

    def convert(self):
        from onnx import TensorProto, helper

        np = self.np
        tfl = self.tflite
        g = self.g
        ops = [g.Operators(k) for k in range(g.OperatorsLength())]
        # Constant folding of the weight chains (buffers, DENSIFY, DEQUANTIZE).
        for k in range(g.TensorsLength()):
            v = self.buffer_value(k)
            if v is not None:
                self.consts[k] = v
        live_ops = []
        for k, op in enumerate(ops):
            name = self.op_name(op)
            ins = [op.Inputs(j) for j in range(op.InputsLength())]
            outs = [op.Outputs(j) for j in range(op.OutputsLength())]
            if name in ("DENSIFY", "DEQUANTIZE") and ins[0] in self.consts:
                # The value keeps its dtype: DEQUANTIZE of fp16 becomes a Cast when emitted.
                self.consts[outs[0]] = self.consts[ins[0]]
                continue
            live_ops.append((k, name, op, ins, outs))
        # Dead-op removal: keep only what the kept outputs need.
        graph_outs = [g.Outputs(j) for j in range(g.OutputsLength())]
        kept = [graph_outs[j] for j in self.keep_outputs]
        needed = set(kept)
        chosen = []
        for k, name, op, ins, outs in reversed(live_ops):
            if any(o in needed for o in outs):
                chosen.append((k, name, op, ins, outs))
                needed.update(i for i in ins if i >= 0 and i not in self.consts)
        chosen.reverse()

        inp = g.Inputs(0)
        in_shape = self.shape(inp)
        self.node("Transpose", [self.input_name], ["input_nchw"], "transpose_input", perm=[0, 3, 1, 2])
        self.names[inp] = ("input_nchw", "nchw")

        for k, name, op, ins, outs in chosen:
            y = f"t{outs[0]}"
            out_shape = self.shape(outs[0])
            if name in ("CONV_2D", "DEPTHWISE_CONV_2D"):
                depthwise = name == "DEPTHWISE_CONV_2D"
                o = self.options(op, tfl.DepthwiseConv2DOptions if depthwise else tfl.Conv2DOptions)
                wshape = self.shape(ins[1])
                kh, kw = wshape[1], wshape[2]
                in_hw = self.shape(ins[0])[1:3]
                stride = [o.StrideH(), o.StrideW()]
                dil = [o.DilationHFactor(), o.DilationWFactor()]
                pads = self.same_pads(in_hw, [kh, kw], stride, dil) if o.Padding() == 0 else [0, 0, 0, 0]
                attrs = dict(kernel_shape=[kh, kw], strides=stride, dilations=dil, pads=pads)
                if depthwise:
                    channels = self.shape(ins[0])[3]
                    if o.DepthMultiplier() not in (0, 1) or wshape[3] != channels:
                        raise ValueError(f"{self.label}: op {k}: depth multiplier != 1")
                    attrs["group"] = channels
                w = self.weight(ins[1], "depthwise" if depthwise else "conv")
                conv_in = [self.act_input(ins[0]), w]
                if len(ins) > 2 and ins[2] >= 0:
                    conv_in.append(self.weight(ins[2], "raw"))
                self.node("Conv", conv_in, [y], f"n{k}_conv", **attrs)
                y = self.act(y, o.FusedActivationFunction(), k)
                self.names[outs[0]] = (y, "nchw")
            elif name == "ADD":
                o = self.options(op, tfl.AddOptions)
                args = []
                for i in ins:
                    args.append(self.weight(i, "nchw") if i in self.consts else self.act_input(i))
                self.node("Add", args, [y], f"n{k}_add")
                y = self.act(y, o.FusedActivationFunction(), k)
                self.names[outs[0]] = (y, "nchw")
            elif name == "PAD":
                p = self.consts[ins[1]].astype(np.int64)  # [rank, 2] in NHWC
                if len(p) == 4:
                    p = p[[0, 3, 1, 2]]
                pads = self.add_init(f"c{ins[1]}_pads", np.concatenate([p[:, 0], p[:, 1]]))
                self.node("Pad", [self.act_input(ins[0]), pads], [y], f"n{k}_pad", mode="constant")
                self.names[outs[0]] = (y, "nchw")
            elif name == "MAX_POOL_2D":
                o = self.options(op, tfl.Pool2DOptions)
                kernel = [o.FilterHeight(), o.FilterWidth()]
                stride = [o.StrideH(), o.StrideW()]
                in_hw = self.shape(ins[0])[1:3]
                pads = self.same_pads(in_hw, kernel, stride, [1, 1]) if o.Padding() == 0 else [0, 0, 0, 0]
                self.node(
                    "MaxPool", [self.act_input(ins[0])], [y], f"n{k}_maxpool",
                    kernel_shape=kernel, strides=stride, pads=pads,
                )
                y = self.act(y, o.FusedActivationFunction(), k)
                self.names[outs[0]] = (y, "nchw")
            elif name == "RESIZE_BILINEAR":
                o = self.options(op, tfl.ResizeBilinearOptions)
                if o.AlignCorners():
                    mode = "align_corners"
                elif o.HalfPixelCenters():
                    mode = "half_pixel"
                else:
                    mode = "asymmetric"
                n, h, w, c = out_shape
                sizes = self.add_init(f"sizes_{n}_{c}_{h}_{w}", np.array([n, c, h, w], dtype=np.int64))
                self.node(
                    "Resize", [self.act_input(ins[0]), "", "", sizes], [y], f"n{k}_resize",
                    mode="linear", coordinate_transformation_mode=mode,
                )
                self.names[outs[0]] = (y, "nchw")
            elif name == "DEPTH_TO_SPACE":
                o = self.options(op, tfl.DepthToSpaceOptions)
                # TFLite's channel order is (block row, block column, channel): ONNX's DCR.
                self.node(
                    "DepthToSpace", [self.act_input(ins[0])], [y], f"n{k}_d2s",
                    blocksize=o.BlockSize(), mode="DCR",
                )
                self.names[outs[0]] = (y, "nchw")
            elif name == "RESHAPE":
                src = self.shape(ins[0])
                # A 1x1 spatial map flattens the same in NCHW and NHWC: no transpose.
                layout = "nchw" if len(src) == 4 and src[1] * src[2] == 1 else "plain"
                shp = self.add_init(f"shape_{'_'.join(map(str, out_shape))}", np.array(out_shape, dtype=np.int64))
                self.node("Reshape", [self.act_input(ins[0], layout), shp], [y], f"n{k}_reshape")
                self.names[outs[0]] = (y, "nchw" if len(out_shape) == 4 else "plain")
            elif name == "LOGISTIC":
                x, layout = self.names[ins[0]]
                self.node("Sigmoid", [x], [y], f"n{k}_sigmoid")
                self.names[outs[0]] = (y, layout)
            elif name == "CONCATENATION":
                o = self.options(op, tfl.ConcatenationOptions)
                rank = len(out_shape)
                axis = o.Axis() % rank
                if rank == 4:
                    axis = [0, 2, 3, 1][axis]
                    args = [self.act_input(i) for i in ins]
                else:
                    args = [self.names[i][0] for i in ins]
                self.node("Concat", args, [y], f"n{k}_concat", axis=axis)
                y = self.act(y, o.FusedActivationFunction(), k)
                self.names[outs[0]] = (y, "nchw" if rank == 4 else "plain")
            else:
                raise ValueError(f"{self.label}: op {k}: {name} is not handled")

        onnx_outputs = []
        for t, oname in zip(kept, self.output_names):
            src = self.act_input(t, "plain")
            self.node("Identity", [src], [oname], f"output_{oname}")
            onnx_outputs.append(helper.make_tensor_value_info(oname, TensorProto.FLOAT, self.shape(t)))
        inits = [self.inits[k] for k in sorted(self.inits) if self.inits[k] is not None]
        graph = helper.make_graph(
            self.nodes,
            self.label,
            [helper.make_tensor_value_info(self.input_name, TensorProto.FLOAT, in_shape)],
            onnx_outputs,
            initializer=inits,
        )
        return graph


MODELS = [
    # (output file, input member, kept TFLite outputs, their ONNX names)
    ("pose_detection.onnx", "pose_detection.tflite", [0, 1], ["boxes", "scores"]),
    (
        "pose_landmark_full.onnx",
        "package/pose_landmark_full.tflite",
        [0, 1, 3, 4],
        ["landmarks", "pose_flag", "heatmap", "world_landmarks"],
    ),
    (
        "pose_landmark_lite.onnx",
        "package/pose_landmark_lite.tflite",
        [0, 1, 3, 4],
        ["landmarks", "pose_flag", "heatmap", "world_landmarks"],
    ),
]


def convert(files, out_name, member, keep, names, fp16):
    import onnx
    from onnx import helper

    label = out_name[: -len(".onnx")]
    graph = Converter(files[member], label, keep, names, "image", fp16).convert()
    model = helper.make_model(
        graph,
        producer_name="handstand tools/blazepose_to_onnx.py",
        producer_version="1",
        opset_imports=[helper.make_opsetid("", 13)],
        doc_string=(
            f"Converted from {member.split('/')[-1]} (sha256 {INPUT_SHA256[member]}) of the npm "
            f"package {NPM_PACKAGE}@{NPM_VERSION} (MediaPipe BlazePose, Apache-2.0)."
        ),
    )
    model.ir_version = 7
    onnx.checker.check_model(model)
    return model.SerializeToString(deterministic=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--package", help=f"path of {TGZ_NAME} (default: npm pack)")
    ap.add_argument("--out", default=os.path.join(REPO, "crates", "handstand-pose", "models"))
    ap.add_argument("--fp32", action="store_true", help="store fp32 weights (no Cast)")
    ap.add_argument("--check-only", action="store_true", help="convert and compare, write nothing")
    ap.add_argument("--no-pin", action="store_true", help="do not check the output checksums")
    args = ap.parse_args()
    ensure_packages()
    files, tgz = fetch_package(args.package)
    det = sha256(files["pose_detection.tflite"])
    if INPUT_SHA256["pose_detection.tflite"] != det:
        sys.exit(f"{tgz}: pose_detection.tflite sha256 {det}, expected {INPUT_SHA256['pose_detection.tflite']}")
    print(f"input {TGZ_NAME} sha256 {TGZ_SHA256}; pose_detection.tflite sha256 {det}")
    failed = False
    for out_name, member, keep, names in MODELS:
        t0 = time.perf_counter()
        data = convert(files, out_name, member, keep, names, not args.fp32)
        digest = sha256(data)
        print(
            f"{out_name}: {len(data)} bytes, sha256 {digest}, converted in "
            f"{time.perf_counter() - t0:.1f} s"
        )
        if not args.no_pin and not args.fp32 and OUTPUT_SHA256[out_name] != digest:
            print(f"  differs from the pinned {OUTPUT_SHA256[out_name]}", file=sys.stderr)
            failed = True
        if not args.check_only:
            os.makedirs(args.out, exist_ok=True)
            with open(os.path.join(args.out, out_name), "wb") as f:
                f.write(data)
    print(json.dumps({"packages": PINNED}))
    if failed:
        sys.exit("output checksums differ from the pinned ones")


if __name__ == "__main__":
    main()
