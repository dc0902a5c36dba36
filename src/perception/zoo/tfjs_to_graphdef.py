#!/usr/bin/env python3
"""Converts a TF.js graph model (model.json + .bin shards) into a frozen TensorFlow GraphDef that
OpenCV 4.6's cv::dnn TensorFlow importer can read. Needs only numpy and protobuf (Debian's
python3-numpy, python3-protobuf): the few TensorFlow messages used are declared below with their
real field numbers, so no TensorFlow install and no protoc run are needed.

Rewrites done (each is a known OpenCV 4.6 import failure, see docs/model_zoo.md):
  * grappler-fused ops (_FusedConv2D, FusedDepthwiseConv2dNative, _FusedMatMul) are split back
    into the plain op + BiasAdd + activation;
  * fp16 / uint8-quantised weights are dequantised to float32 Const nodes;
  * scalar constants go to float_val/int_val (a scalar in tensor_content crashes the importer);
  * binary ops with a constant first operand, or with the squeeze-excite vector first, are
    swapped so the broadcast operand is second;
  * Prelu -> relu(x) + alpha*(x - relu(x)); Maximum(x,0) -> Relu; Minimum(x,6) -> Relu6;
  * with --channel-scale, a feature map times a per-channel vector computed from a Mean
    (squeeze-excite's gate) becomes one ChannelScale node: OpenCV 4.6 imports that multiply as
    a broadcasting Eltwise, 10-15% of CenterNet's time; libdroidlet registers a ChannelScale
    layer with cv::dnn (perception/cv_util.cpp), so only its loaders can read such a graph;
  * the graph is pruned to the requested outputs; optionally an input prefix is replaced by a
    float placeholder feeding a given node.
"""
import argparse
import json
import os
import sys

import numpy as np
from google.protobuf import descriptor_pb2, descriptor_pool, json_format, message_factory

# --- the subset of tensorflow/core/framework/*.proto we need, with TensorFlow's field numbers ---

F = descriptor_pb2.FieldDescriptorProto


def _field(msg, name, number, ftype, label=F.LABEL_OPTIONAL, type_name=None, packed=None, oneof=None):
    f = msg.field.add(name=name, number=number, type=ftype, label=label)
    if type_name:
        f.type_name = type_name
    if packed is not None:
        f.options.packed = packed
    if oneof is not None:
        f.oneof_index = oneof
    return f


def _build_messages():
    fd = descriptor_pb2.FileDescriptorProto(name="droidlet_tf_subset.proto", package="tensorflow", syntax="proto3")
    dt = fd.enum_type.add(name="DataType")
    for name, num in [("DT_INVALID", 0), ("DT_FLOAT", 1), ("DT_DOUBLE", 2), ("DT_INT32", 3), ("DT_UINT8", 4),
                      ("DT_INT16", 5), ("DT_INT8", 6), ("DT_STRING", 7), ("DT_COMPLEX64", 8), ("DT_INT64", 9),
                      ("DT_BOOL", 10), ("DT_QINT8", 11), ("DT_QUINT8", 12), ("DT_QINT32", 13), ("DT_BFLOAT16", 14),
                      ("DT_QINT16", 15), ("DT_QUINT16", 16), ("DT_UINT16", 17), ("DT_COMPLEX128", 18),
                      ("DT_HALF", 19), ("DT_RESOURCE", 20), ("DT_VARIANT", 21), ("DT_UINT32", 22), ("DT_UINT64", 23)]:
        dt.value.add(name=name, number=num)
    R, O = F.LABEL_REPEATED, F.LABEL_OPTIONAL
    shape = fd.message_type.add(name="TensorShapeProto")
    dim = shape.nested_type.add(name="Dim")
    _field(dim, "size", 1, F.TYPE_INT64)
    _field(dim, "name", 2, F.TYPE_STRING)
    _field(shape, "dim", 2, F.TYPE_MESSAGE, R, ".tensorflow.TensorShapeProto.Dim")
    _field(shape, "unknown_rank", 3, F.TYPE_BOOL)
    t = fd.message_type.add(name="TensorProto")
    _field(t, "dtype", 1, F.TYPE_ENUM, O, ".tensorflow.DataType")
    _field(t, "tensor_shape", 2, F.TYPE_MESSAGE, O, ".tensorflow.TensorShapeProto")
    _field(t, "version_number", 3, F.TYPE_INT32)
    _field(t, "tensor_content", 4, F.TYPE_BYTES)
    _field(t, "float_val", 5, F.TYPE_FLOAT, R, packed=True)
    _field(t, "double_val", 6, F.TYPE_DOUBLE, R, packed=True)
    _field(t, "int_val", 7, F.TYPE_INT32, R, packed=True)
    _field(t, "string_val", 8, F.TYPE_BYTES, R)
    _field(t, "int64_val", 10, F.TYPE_INT64, R, packed=True)
    _field(t, "bool_val", 11, F.TYPE_BOOL, R, packed=True)
    _field(t, "half_val", 13, F.TYPE_INT32, R, packed=True)
    a = fd.message_type.add(name="AttrValue")
    lv = a.nested_type.add(name="ListValue")
    _field(lv, "s", 2, F.TYPE_BYTES, R)
    _field(lv, "i", 3, F.TYPE_INT64, R, packed=True)
    _field(lv, "f", 4, F.TYPE_FLOAT, R, packed=True)
    _field(lv, "b", 5, F.TYPE_BOOL, R, packed=True)
    _field(lv, "type", 6, F.TYPE_ENUM, R, ".tensorflow.DataType", packed=True)
    _field(lv, "shape", 7, F.TYPE_MESSAGE, R, ".tensorflow.TensorShapeProto")
    _field(lv, "tensor", 8, F.TYPE_MESSAGE, R, ".tensorflow.TensorProto")
    a.oneof_decl.add(name="value")
    _field(a, "list", 1, F.TYPE_MESSAGE, O, ".tensorflow.AttrValue.ListValue", oneof=0)
    _field(a, "s", 2, F.TYPE_BYTES, oneof=0)
    _field(a, "i", 3, F.TYPE_INT64, oneof=0)
    _field(a, "f", 4, F.TYPE_FLOAT, oneof=0)
    _field(a, "b", 5, F.TYPE_BOOL, oneof=0)
    _field(a, "type", 6, F.TYPE_ENUM, O, ".tensorflow.DataType", oneof=0)
    _field(a, "shape", 7, F.TYPE_MESSAGE, O, ".tensorflow.TensorShapeProto", oneof=0)
    _field(a, "tensor", 8, F.TYPE_MESSAGE, O, ".tensorflow.TensorProto", oneof=0)
    _field(a, "placeholder", 9, F.TYPE_STRING, oneof=0)
    n = fd.message_type.add(name="NodeDef")
    entry = n.nested_type.add(name="AttrEntry")
    entry.options.map_entry = True
    _field(entry, "key", 1, F.TYPE_STRING)
    _field(entry, "value", 2, F.TYPE_MESSAGE, O, ".tensorflow.AttrValue")
    _field(n, "name", 1, F.TYPE_STRING)
    _field(n, "op", 2, F.TYPE_STRING)
    _field(n, "input", 3, F.TYPE_STRING, R)
    _field(n, "device", 4, F.TYPE_STRING)
    _field(n, "attr", 5, F.TYPE_MESSAGE, R, ".tensorflow.NodeDef.AttrEntry")
    v = fd.message_type.add(name="VersionDef")
    _field(v, "producer", 1, F.TYPE_INT32)
    _field(v, "min_consumer", 2, F.TYPE_INT32)
    _field(v, "bad_consumers", 3, F.TYPE_INT32, R, packed=True)
    g = fd.message_type.add(name="GraphDef")
    _field(g, "node", 1, F.TYPE_MESSAGE, R, ".tensorflow.NodeDef")
    _field(g, "versions", 4, F.TYPE_MESSAGE, O, ".tensorflow.VersionDef")
    pool = descriptor_pool.DescriptorPool()
    pool.Add(fd)
    get = getattr(message_factory, "GetMessageClass", None)
    if get is None:
        factory = message_factory.MessageFactory(pool)
        get = factory.GetPrototype
    return {k: get(pool.FindMessageTypeByName("tensorflow." + k)) for k in ("GraphDef", "NodeDef", "AttrValue", "TensorProto")}


MSG = _build_messages()
DT_FLOAT, DT_INT32, DT_INT64, DT_BOOL = 1, 3, 9, 10
NP_TO_DT = {np.dtype(np.float32): DT_FLOAT, np.dtype(np.int32): DT_INT32, np.dtype(np.int64): DT_INT64,
            np.dtype(np.bool_): DT_BOOL}


def fail(msg):
    sys.stderr.write("tfjs_to_graphdef: " + msg + "\n")
    sys.exit(1)


# --- weights ---

def read_weights(model_dir, manifest):
    """Name -> float32/int32 ndarray, dequantising fp16 and uint8 (scale/min) weights."""
    out = {}
    for group in manifest:
        buf = b"".join(open(os.path.join(model_dir, p), "rb").read() for p in group["paths"])
        off = 0
        for w in group["weights"]:
            shape = w["shape"]
            count = int(np.prod(shape)) if shape else 1
            q = w.get("quantization")
            if q:
                qdt = {"float16": np.float16, "uint8": np.uint8, "uint16": np.uint16}[q["dtype"]]
                raw = np.frombuffer(buf, dtype=qdt, count=count, offset=off)
                off += raw.nbytes
                if q["dtype"] == "float16":
                    arr = raw.astype(np.float32)
                else:
                    arr = raw.astype(np.float32) * q["scale"] + q["min"]
                if w["dtype"] == "int32":
                    arr = np.round(arr).astype(np.int32)
            else:
                dt = {"float32": np.float32, "int32": np.int32, "bool": np.bool_}[w["dtype"]]
                arr = np.frombuffer(buf, dtype=dt, count=count, offset=off).copy()
                off += arr.nbytes
            out[w["name"]] = arr.reshape(shape) if shape else arr.reshape(())
        if off != len(buf):
            fail("weight shards of %s: %d bytes read of %d" % (group["paths"], off, len(buf)))
    return out


def make_tensor(arr):
    t = MSG["TensorProto"]()
    arr = np.asarray(arr)
    if arr.dtype not in NP_TO_DT:
        arr = arr.astype(np.float32)
    t.dtype = NP_TO_DT[arr.dtype]
    for d in arr.shape:
        t.tensor_shape.dim.add(size=int(d))
    if arr.ndim == 0:  # OpenCV reads scalars from the *_val fields only
        if t.dtype == DT_FLOAT:
            t.float_val.append(float(arr))
        elif t.dtype == DT_BOOL:
            t.bool_val.append(bool(arr))
        elif t.dtype == DT_INT64:
            t.int64_val.append(int(arr))
        else:
            t.int_val.append(int(arr))
    else:
        t.tensor_content = arr.tobytes()
    return t


# --- graph editing ---

class Graph:
    def __init__(self, nodes):
        self.nodes = list(nodes)
        self.by_name = {n.name: n for n in self.nodes}

    def add(self, name, op, inputs, attrs=None, before=None):
        n = MSG["NodeDef"](name=name, op=op)
        n.input.extend(inputs)
        for k, v in (attrs or {}).items():
            n.attr[k].CopyFrom(v)
        self.nodes.append(n)
        self.by_name[name] = n
        return n

    def const(self, name, arr):
        a = MSG["AttrValue"]()
        a.tensor.CopyFrom(make_tensor(arr))
        t = MSG["AttrValue"]()
        t.type = a.tensor.dtype
        return self.add(name, "Const", [], {"value": a, "dtype": t})

    def producer(self, inp):
        return self.by_name.get(inp.lstrip("^").split(":")[0])

    def const_value(self, inp):
        n = self.producer(inp)
        if n is None or n.op != "Const":
            return None
        return tensor_value(n.attr["value"].tensor)


def tensor_value(t):
    shape = [d.size for d in t.tensor_shape.dim]
    dt = {DT_FLOAT: np.float32, DT_INT32: np.int32, DT_INT64: np.int64, DT_BOOL: np.bool_}.get(t.dtype)
    if dt is None:
        return None
    if t.tensor_content:
        return np.frombuffer(t.tensor_content, dtype=dt).reshape(shape)
    vals = list(t.float_val) if dt == np.float32 else list(t.int_val) or list(t.int64_val) or list(t.bool_val)
    if not vals:
        return np.zeros(shape, dtype=dt)
    count = int(np.prod(shape)) if shape else 1
    return np.resize(np.array(vals, dtype=dt), count).reshape(shape)


def attr_copy(src, keys):
    return {k: src.attr[k] for k in keys if k in src.attr}


def split_fused(g):
    """_FusedConv2D / FusedDepthwiseConv2dNative / _FusedMatMul -> op + BiasAdd + activation."""
    out_nodes = []
    for n in list(g.nodes):
        if n.op not in ("_FusedConv2D", "FusedDepthwiseConv2dNative", "_FusedMatMul"):
            out_nodes.append(n)
            continue
        ops = [s.decode() for s in n.attr["fused_ops"].list.s]
        base_op = {"_FusedConv2D": "Conv2D", "FusedDepthwiseConv2dNative": "DepthwiseConv2dNative",
                   "_FusedMatMul": "MatMul"}[n.op]
        if not ops or ops[0] != "BiasAdd":
            fail("%s: unsupported fused_ops %s" % (n.name, ops))
        x, w, b = n.input[0], n.input[1], n.input[2]
        extra = list(n.input[3:])
        keep = ["T", "strides", "padding", "data_format", "dilations", "explicit_paddings", "transpose_a", "transpose_b"]
        attrs = attr_copy(n, keep)
        if n.op != "_FusedConv2D":
            attrs.pop("explicit_paddings", None)
        if base_op == "MatMul":
            attrs = attr_copy(n, ["T", "transpose_a", "transpose_b"])
        act = ops[1] if len(ops) > 1 else None
        raw_name = n.name + "/_raw"
        bias_name = n.name if act is None else n.name + "/_bias"
        conv = MSG["NodeDef"](name=raw_name, op=base_op)
        conv.input.extend([x, w])
        for k, v in attrs.items():
            conv.attr[k].CopyFrom(v)
        bias = MSG["NodeDef"](name=bias_name, op="BiasAdd")
        bias.input.extend([raw_name, b])
        bias.attr["T"].CopyFrom(n.attr["T"])
        if "data_format" in n.attr and base_op != "MatMul":
            bias.attr["data_format"].CopyFrom(n.attr["data_format"])
        out_nodes += [conv, bias]
        if act in ("Relu", "Relu6", "Elu", "Sigmoid", "Tanh"):
            a = MSG["NodeDef"](name=n.name, op=act)
            a.input.append(bias_name)
            a.attr["T"].CopyFrom(n.attr["T"])
            out_nodes.append(a)
        elif act == "LeakyRelu":
            a = MSG["NodeDef"](name=n.name, op="LeakyRelu")
            a.input.append(bias_name)
            a.attr["T"].CopyFrom(n.attr["T"])
            a.attr["alpha"].f = n.attr["leakyrelu_alpha"].f if "leakyrelu_alpha" in n.attr else 0.2
            out_nodes.append(a)
        elif act == "Prelu":
            out_nodes += prelu_nodes(n.name, bias_name, extra[0], n.attr["T"])
        elif act is not None:
            fail("%s: unsupported fused activation %s" % (n.name, act))
    g.nodes = out_nodes
    g.by_name = {m.name: m for m in g.nodes}


def prelu_nodes(name, x, alpha, t_attr):
    """relu(x) + alpha * (x - relu(x)): Prelu has no OpenCV TensorFlow mapping."""
    def node(nm, op, ins):
        m = MSG["NodeDef"](name=nm, op=op)
        m.input.extend(ins)
        m.attr["T"].CopyFrom(t_attr)
        return m
    return [node(name + "/_relu", "Relu", [x]), node(name + "/_neg", "Sub", [x, name + "/_relu"]),
            node(name + "/_scaled", "Mul", [name + "/_neg", alpha]), node(name, "AddV2", [name + "/_relu", name + "/_scaled"])]


def rewrite_ops(g, se_hint):
    out_nodes = []
    for n in g.nodes:
        if n.op == "Prelu":
            out_nodes += prelu_nodes(n.name, n.input[0], n.input[1], n.attr["T"])
            continue
        if n.op in ("Maximum", "Minimum") and len(n.input) == 2:
            c = g.const_value(n.input[1])
            x = n.input[0]
            if c is None:
                c, x = g.const_value(n.input[0]), n.input[1]
            if c is not None and c.size == 1:
                v = float(c.reshape(-1)[0])
                if n.op == "Maximum" and v == 0.0:
                    n.op = "Relu"
                elif n.op == "Minimum" and v == 6.0:
                    n.op = "Relu6"
                if n.op in ("Relu", "Relu6"):
                    del n.input[:]
                    n.input.append(x)
        if n.op in ("Mul", "Add", "AddV2") and len(n.input) == 2:
            first_const = g.const_value(n.input[0]) is not None and g.const_value(n.input[1]) is None
            se_first = bool(se_hint) and se_hint in n.input[0] and se_hint not in n.input[1] and se_hint in n.name
            if first_const or se_first:
                a, b = n.input[0], n.input[1]
                n.input[0], n.input[1] = b, a
        out_nodes.append(n)
    g.nodes = out_nodes
    g.by_name = {m.name: m for m in g.nodes}


def channel_scales(g):
    """x * s, s a per-channel vector computed from a Mean (squeeze-excite) -> ChannelScale(x, s)."""
    through = {"Mul", "Add", "AddV2", "Relu", "Relu6", "Sigmoid", "Conv2D", "BiasAdd"}

    def from_mean(inp, depth=0):
        n = g.producer(inp)
        if n is None or depth > 8:
            return False
        if n.op == "Mean":
            return True
        if n.op not in through:
            return False
        return any(from_mean(i, depth + 1) for i in n.input if g.const_value(i) is None)

    count = 0
    for n in g.nodes:
        if n.op != "Mul" or len(n.input) != 2:
            continue
        a, b = n.input[0], n.input[1]
        if g.const_value(a) is not None or g.const_value(b) is not None:
            continue
        fa, fb = from_mean(a), from_mean(b)
        if fa == fb:  # both or neither: not a gate on a feature map
            continue
        if fa:
            a, b = b, a
        n.op = "ChannelScale"
        del n.input[:]
        n.input.extend([a, b])
        for k in [k for k in n.attr if k != "T"]:
            del n.attr[k]
        count += 1
    return count


def prune(g, outputs):
    keep, stack = set(), [o.split(":")[0] for o in outputs]
    while stack:
        name = stack.pop()
        if name in keep:
            continue
        n = g.by_name.get(name)
        if n is None:
            fail("node '%s' needed by the outputs does not exist" % name)
        keep.add(name)
        stack += [i.lstrip("^").split(":")[0] for i in n.input]
    g.nodes = [n for n in g.nodes if n.name in keep]
    for n in g.nodes:  # control dependencies mean nothing to OpenCV
        ins = [i for i in n.input if not i.startswith("^")]
        del n.input[:]
        n.input.extend(ins)
    g.by_name = {m.name: m for m in g.nodes}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("model_json")
    ap.add_argument("output_pb")
    ap.add_argument("--outputs", required=True, help="comma-separated node names to keep")
    ap.add_argument("--se-hint", default="", help="name part of squeeze-excite scopes whose Mul operands are swapped")
    ap.add_argument("--channel-scale", action="store_true",
                    help="write squeeze-excite multiplies as ChannelScale nodes (libdroidlet's cv::dnn layer)")
    ap.add_argument("--feed", default="", help="NODE:INDEX - replace that input of NODE by a float placeholder")
    ap.add_argument("--input-name", default="input", help="name of the placeholder made by --feed")
    ap.add_argument("--input-shape", default="", help="placeholder shape for --feed, e.g. 1,192,192,3")
    a = ap.parse_args()

    try:
        model = json.load(open(a.model_json))
    except (OSError, ValueError) as e:
        fail("cannot read %s: %s" % (a.model_json, e))
    topo = model.get("modelTopology")
    if not topo or "node" not in topo:
        fail("%s is not a TF.js graph model (no modelTopology.node)" % a.model_json)
    weights = read_weights(os.path.dirname(os.path.abspath(a.model_json)), model.get("weightsManifest", []))
    gd = MSG["GraphDef"]()
    json_format.ParseDict({"node": topo["node"], "versions": topo.get("versions", {})}, gd, ignore_unknown_fields=True)
    g = Graph(gd.node)
    for n in g.nodes:
        if n.op == "Const" and n.name in weights:
            n.attr["value"].tensor.CopyFrom(make_tensor(weights[n.name]))
            n.attr["dtype"].type = n.attr["value"].tensor.dtype
        elif n.op == "Const" and n.attr["value"].tensor.dtype in (DT_FLOAT, DT_INT32):
            v = tensor_value(n.attr["value"].tensor)  # re-store inline constants in OpenCV's preferred form
            if v is not None:
                n.attr["value"].tensor.CopyFrom(make_tensor(v))

    if a.feed:
        node_name, _, idx = a.feed.rpartition(":")
        target = g.by_name.get(node_name)
        if target is None:
            fail("--feed: no node '%s'" % node_name)
        shape_attr = MSG["AttrValue"]()
        if a.input_shape:
            for d in a.input_shape.split(","):
                shape_attr.shape.dim.add(size=int(d))
        dtype_attr = MSG["AttrValue"]()
        dtype_attr.type = DT_FLOAT
        name = a.input_name
        if name in g.by_name:
            del g.by_name[name]
            g.nodes = [n for n in g.nodes if n.name != name]
        g.add(name, "Placeholder", [], {"dtype": dtype_attr, "shape": shape_attr})
        target.input[int(idx)] = name

    split_fused(g)
    rewrite_ops(g, a.se_hint)
    scales = channel_scales(g) if a.channel_scale else 0
    outputs = [o for o in a.outputs.split(",") if o]
    prune(g, outputs)

    out = MSG["GraphDef"]()
    out.node.extend(g.nodes)
    out.versions.producer = gd.versions.producer or 1
    tmp = a.output_pb + ".tmp"
    with open(tmp, "wb") as f:
        f.write(out.SerializeToString())
    os.replace(tmp, a.output_pb)
    print("wrote %s: %d nodes (%d channel scales), outputs %s" % (a.output_pb, len(out.node), scales, ",".join(outputs)))


if __name__ == "__main__":
    main()
