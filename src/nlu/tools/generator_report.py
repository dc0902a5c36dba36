#!/usr/bin/env python3
"""Coverage report for the template generator (`droidlet nlu generate`).

Prints counts per dialogue type, action type and construction of N generated examples, validates
them against droidlet's JSON schema when DROIDLET_DSL_SCHEMA_DIR is set (and jsonschema is
installed), and, when DROIDLET_NSP_DATA_DIR is set, the fraction of logical-form skeletons (the
logical form with span values removed, triples as sets) of the shared evaluation files that the
generator can produce: whole logical forms and every sub-tree. The shared files are only read
here, never copied.

usage: generator_report.py DROIDLET_LAUNCHER_OR_BINARY [--n N] [--seed S] [--jsonl FILE]
  e.g. src/nlu/tools/generator_report.py ./droidlet --n 50000
"""
import argparse
import collections
import glob
import json
import os
import re
import subprocess
import sys

FIXED_RE = re.compile(r"^[A-Z_]+$")


def is_span(v):
    return isinstance(v, list) and len(v) == 2 and isinstance(v[0], int) and isinstance(v[1], list)


def skel(v, key=None):
    """The logical form with spans (or, in text-leaf records, words) replaced by 'S'."""
    if is_span(v):
        return "S"
    if isinstance(v, dict):
        if list(v.keys()) == ["fixed_value"]:
            return "F:" + str(v["fixed_value"])
        out = {}
        for k, x in v.items():
            if k == "text_span":
                continue
            out[k] = skel(x, k)
        return out
    if isinstance(v, list):
        items = [skel(x, key) for x in v]
        if v and all(isinstance(x, dict) for x in v) and key == "triples":
            items = sorted(items, key=lambda d: json.dumps(d, sort_keys=True))
        return items
    if isinstance(v, str) and key in SPAN_KEYS:
        if key == "special_reference" or (FIXED_RE.match(v) and key not in ("obj_text", "subj_text")):
            return "F:" + v
        if key in ("obj_text", "subj_text") and v in FIXED_IN_TRIPLES:
            return "F:" + v
        if key in ("relative_yaw", "relative_pitch") and re.match(r"^-?\d+$", v):
            return "F:" + v
        return "S"
    return v


SPAN_KEYS = {"obj_text", "subj_text", "steps", "has_measure", "coordinates_span", "random", "block_type",
             "target_action_type", "value", "value_extractor", "comparison_measure", "relative_yaw",
             "relative_pitch", "special_reference", "ordinal", "special", "author", "yaw", "pitch"}
FIXED_IN_TRIPLES = {"SELF", "SPEAKER", "CURRENTLY_RUNNING", "FINISHED", "BUILD", "MOVE", "DIG", "DESTROY", "FILL",
                    "SPAWN", "DANCE", "GET", "SCOUT", "FREEBUILD", "STOP", "RESUME", "UNDO", "AGENT"}


def key(v):
    return json.dumps(skel(v), sort_keys=True)


def subtrees(lf):
    """(parent key, skeleton) of every dict node."""
    out = []

    def walk(v, k):
        if isinstance(v, dict) and list(v.keys()) != ["fixed_value"]:
            out.append(k + "=" + json.dumps(skel(v, k), sort_keys=True))
            for kk, x in v.items():
                if kk != "text_span":
                    walk(x, kk)
        elif isinstance(v, list) and not is_span(v):
            for x in v:
                walk(x, k)

    walk(lf, "ROOT")
    return out


def features(lf):
    """Construction names present in a logical form."""
    f = set()
    d = json.dumps(lf)
    for word, name in [('"random"', "count"), ('"ALL"', "all"), ('"argval"', "argval"),
                       ('"contains_coreference"', "coreference"), ('"BETWEEN"', "between"),
                       ('"coordinates_span"', "coordinates"), ('"steps"', "steps"), ('"has_measure"', "units"),
                       ('"repeat"', "repeat"), ('"remove_condition"', "run_count"), ('"TIME"', "time_condition"),
                       ('"NEVER"', "never_condition"), ('"ADJACENT_TO_BLOCK_TYPE"', "block_condition"),
                       ('"SPEAKER_LOOK"', "speaker_look"), ('"selector": {"location"', "located_selector"),
                       ('"body_turn"', "turn"), ('"look_turn"', "look"), ('"point"', "point"),
                       ('"dance_pattern"', "move_around"), ('"replace"', "replace"), ('"task_info"', "task_info"),
                       ('"num_blocks"', "num_blocks"), ('"receiver"', "receiver")]:
        if word in d:
            f.add(name)
    if len(lf.get("action_sequence", [])) > 1:
        f.add("composite")
    return f


def load_generated(args):
    if args.jsonl:
        with open(args.jsonl) as fh:
            return [json.loads(l) for l in fh if l.strip()]
    cmd = [args.binary, "nlu", "generate", "--n", str(args.n), "--seed", str(args.seed)]
    run = subprocess.run(cmd, capture_output=True, text=True, check=True)
    return [json.loads(l) for l in run.stdout.splitlines() if l.strip()]


def validate(records):
    schema_dir = os.environ.get("DROIDLET_DSL_SCHEMA_DIR")
    if not schema_dir:
        print("schema: skipped (DROIDLET_DSL_SCHEMA_DIR not set)")
        return
    try:
        import jsonschema
        import warnings
    except ImportError:
        print("schema: skipped (python3-jsonschema not installed)")
        return
    store = {}
    for name in ("grammar_spec", "action_dict_components", "filters", "other_dialogue", "array_and_string_span"):
        with open(os.path.join(schema_dir, name + ".schema.json")) as fh:
            s = json.load(fh)
        store[s["$id"]] = s
    root = store["grammar_spec.schema.json"]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        resolver = jsonschema.RefResolver(base_uri="", referrer=root, store=store)
        validator = jsonschema.Draft7Validator(root, resolver=resolver)
        bad = collections.Counter()
        example = {}
        for r in records:
            lf = r["logical_form"]
            if validator.is_valid(lf):
                continue
            acts = lf.get("action_sequence", [])
            if any(a.get("action_type") == "DROP" for a in acts):
                k = "DROP, a project action type the schema does not list"
            elif any(a.get("stop_condition", {}).get("condition_type") == "TIME" for a in acts):
                k = "TIME stop condition (the interpreter's form; the schema lists NEVER and ADJACENT only)"
            elif any("remove_condition" in a for a in acts):
                k = "remove_condition on an action of a sequence (droidlet's data; the schema types it wrongly)"
            else:
                k = "other"
            bad[k] += 1
            example.setdefault(k, r["utterance"])
    print(f"schema: {len(records) - sum(bad.values())}/{len(records)} valid")
    for k, n in bad.items():
        print(f"  invalid ({k}): {n}, e.g. '{example[k]}'")


def shared_records(data_dir):
    files = sorted(glob.glob(os.path.join(data_dir, "templated", "*.jsonl")))
    for f in files:
        with open(f) as fh:
            yield os.path.basename(f)[:-6], [json.loads(l) for l in fh if l.strip()]
    human = os.path.join(data_dir, "annotated.jsonl")
    if os.path.exists(human):
        with open(human) as fh:
            rs = [json.loads(l) for l in fh if l.strip()]
        yield "human(head)", [r for r in rs if r.get("kind") == "command" and r.get("format", "").startswith(("head_spans", "head_resolved"))]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary", nargs="?", default="./droidlet")
    ap.add_argument("--n", type=int, default=50000)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--jsonl")
    args = ap.parse_args()
    gen = load_generated(args)

    dialogue, actions, feats = collections.Counter(), collections.Counter(), collections.Counter()
    for r in gen:
        lf = r["logical_form"]
        dialogue[lf["dialogue_type"] + (" (2 turns)" if r.get("history") else "")] += 1
        for a in lf.get("action_sequence", []):
            actions[a["action_type"]] += 1
        for f in features(lf):
            feats[f] += 1
    print(f"{len(gen)} generated examples, {len({r['utterance'] + '|' + '|'.join(r.get('history', [])) for r in gen})} distinct")
    print("dialogue types:", ", ".join(f"{k} {v}" for k, v in dialogue.most_common()))
    print("action types:  ", ", ".join(f"{k} {v}" for k, v in actions.most_common()))
    print("constructions: ", ", ".join(f"{k} {v}" for k, v in feats.most_common()))
    validate(gen)

    data_dir = os.environ.get("DROIDLET_NSP_DATA_DIR")
    if not data_dir:
        print("coverage: skipped (DROIDLET_NSP_DATA_DIR not set)")
        return 0
    whole = {key(r["logical_form"]) for r in gen}
    parts = set()
    for r in gen:
        parts.update(subtrees(r["logical_form"]))
    print(f"\nskeleton coverage of the shared data ({len(whole)} generated skeletons, {len(parts)} sub-trees)")
    print(f"{'file':<14}{'records':>8}{'LF covered':>12}{'distinct':>10}{'covered':>9}{'sub-trees covered':>19}")
    for name, recs in shared_records(data_dir):
        ks = [key(r["logical_form"]) for r in recs]
        hit = sum(k in whole for k in ks)
        distinct = set(ks)
        dhit = sum(k in whole for k in distinct)
        st = [s for r in recs for s in subtrees(r["logical_form"])]
        sthit = sum(s in parts for s in st)
        print(f"{name:<14}{len(recs):>8}{100.0 * hit / max(1, len(recs)):>11.1f}%{len(distinct):>10}"
              f"{100.0 * dhit / max(1, len(distinct)):>8.1f}%{100.0 * sthit / max(1, len(st)):>18.1f}%")
    return 0


if __name__ == "__main__":
    sys.exit(main())
