#!/usr/bin/env python3
"""Writes frozen_test.jsonl and dev.jsonl from the hand-written records below.

Every sentence here was written for libdroidlet (none is taken from droidlet's data). Gold logical
forms are written in text form (the words a span covers) and turned into span form here, so a
record can never point at the wrong token. Run from this directory:  python3 make_sets.py
The frozen set is scored, never studied: see README.md.
"""
import json
import re
import sys

# ---- tokens: the project's tokenizer (spaCy's rules) on the sentences used here ------------------
CONTRACTIONS = ["n't", "'s", "'d", "'m", "'re", "'ll", "'ve"]


def tokens(text):
    out = []
    for w in text.lower().split():
        tail = []
        while w and w[-1] in ",.?!;:":
            tail.insert(0, w[-1])
            w = w[:-1]
        lead = []
        while w and w[0] in "\"(":
            lead.append(w[0])
            w = w[1:]
        parts = []
        for c in CONTRACTIONS:
            if w.endswith(c) and len(w) > len(c):
                stem = w[: -len(c)]
                if c == "n't" and stem == "ca":
                    pass
                parts = [stem, c]
                break
        out += lead + (parts or ([w] if w else [])) + tail
    return out


# ---- logical-form helpers (text form; span leaves are strings of the sentence's words) -----------
SPAN_KEYS = {"obj_text", "subj_text", "target_action_type", "steps", "block_type", "has_measure", "coordinates_span"}
FIXED_KEYS = {"special_reference", "relative_yaw", "relative_pitch", "ordinal", "special"}


def cmd(*actions):
    return {"dialogue_type": "HUMAN_GIVE_COMMAND", "action_sequence": list(actions)}


def F(name=None, colour=None, size=None, block=None, tag=None, coref=False, count=None, all_=False, loc=None,
      argval=None):
    """FILTERS of a described object. count: words of a counted reference (DISALLOWED)."""
    f = {}
    tr = []
    for pred, v in (("has_name", name), ("has_colour", colour), ("has_size", size), ("has_block_type", block),
                    ("has_tag", tag)):
        if v:
            tr.append({"pred_text": pred, "obj_text": v})
    if tr:
        f["triples"] = tr
    if coref:
        f["contains_coreference"] = "yes"
    sel = {}
    if count:
        sel["return_quantity"] = {"random": count}
        sel["same"] = "DISALLOWED"
    if all_:
        sel["return_quantity"] = "ALL"
    if argval:
        sel["return_quantity"] = {"argval": argval}
    if loc:
        sel["location"] = loc
    if sel:
        f["selector"] = sel
    return f


def R(**kw):
    return {"filters": F(**kw)}


def nearest(source):
    """The first by distance from `source` (a reference object)."""
    return {"ordinal": "FIRST", "polarity": "MIN",
            "quantity": {"attribute": {"linear_extent": {"source": source}}}}


def SP(who):
    return {"special_reference": who}


def L(ref=None, d=None, steps=None, coref=False, ref2=None):
    loc = {}
    if coref:
        loc["contains_coreference"] = "yes"
    if ref2 is not None:
        loc["reference_object_1"] = ref
        loc["reference_object_2"] = ref2
    elif ref is not None:
        loc["reference_object"] = ref
    elif d and not coref:
        loc["reference_object"] = {"special_reference": "AGENT"}  # a bare direction is the agent's
    if d:
        loc["relative_direction"] = d
    if steps:
        loc["steps"] = steps
    return loc


def move(loc=None):
    a = {"action_type": "MOVE"}
    if loc is not None:
        a["location"] = loc
    return a


def follow(ref):
    return {"action_type": "MOVE", "location": {"reference_object": ref}, "stop_condition": {"condition_type": "NEVER"}}


def destroy(ref):
    return {"action_type": "DESTROY", "reference_object": ref}


def schem(name=None, colour=None, size=None, block=None, count=None, extra=()):
    f = F(name=name, colour=colour, size=size, block=block)
    f.setdefault("triples", [])
    f["triples"] += [{"pred_text": p, "obj_text": v} for p, v in extra]
    if not f["triples"]:
        del f["triples"]
    if count:
        f["selector"] = {"return_quantity": {"random": count}, "same": "ALLOWED"}
    return {"filters": f}


def build(s, loc=None):
    a = {"action_type": "BUILD", "schematic": s}
    if loc is not None:
        a["location"] = loc
    return a


def copy(ref, loc=None):
    a = {"action_type": "BUILD", "reference_object": ref}
    if loc is not None:
        a["location"] = loc
    return a


def dig(s=None, loc=None):
    a = {"action_type": "DIG"}
    if s is not None:
        a["schematic"] = s
    if loc is not None:
        a["location"] = loc
    return a


def fill(ref, block=None):
    a = {"action_type": "FILL", "reference_object": ref}
    if block:
        a["schematic"] = {"filters": {"triples": [{"pred_text": "has_block_type", "obj_text": block}]}}
    return a


def spawn(ref):
    return {"action_type": "SPAWN", "reference_object": ref}


def dance(name):
    return {"action_type": "DANCE", "dance_type": {"filters": {"triples": [{"pred_text": "has_name", "obj_text": name}]}}}


def turn(yaw):
    return {"action_type": "DANCE", "dance_type": {"body_turn": {"relative_yaw": yaw}}}


def look(ref):
    return {"action_type": "DANCE", "dance_type": {"look_turn": {"location": {"reference_object": ref}}}}


def point(ref):
    return {"action_type": "DANCE", "dance_type": {"point": {"location": {"reference_object": ref}}}}


def get(ref, to=None):
    a = {"action_type": "GET", "reference_object": ref}
    if to is not None:
        a["receiver"] = {"reference_object": to}
    return a


def scout(ref):
    return {"action_type": "SCOUT", "reference_object": ref}


def ctl(kind, target=None):
    a = {"action_type": kind}
    if target:
        a["target_action_type"] = target
    return a


def drop():
    return {"action_type": "DROP"}


def ask(filters):
    return {"dialogue_type": "GET_MEMORY", "filters": filters}


def where(name):
    return ask({"output": {"attribute": "LOCATION"}, "triples": [{"pred_text": "has_name", "obj_text": name}]})


def colour_of(f):
    f = dict(f)
    f["output"] = {"attribute": "COLOUR"}
    return ask(f)


def count_of(f):
    f = dict(f)
    f["output"] = "COUNT"
    f["memory_type"] = "REFERENCE_OBJECT"
    return ask(f)


def name_of_that():
    return ask({"memory_type": "REFERENCE_OBJECT", "contains_coreference": "yes", "output": {"attribute": "NAME"}})


DOING = ask({"memory_type": "TASKS", "triples": [{"pred_text": "has_tag", "obj_text": "CURRENTLY_RUNNING"}],
             "output": {"attribute": "NAME"}})


def tag(filters, pred, value):
    return {"dialogue_type": "PUT_MEMORY", "filters": filters,
            "upsert": {"memory_data": {"memory_type": "TRIPLE", "triples": [{"pred_text": pred, "obj_text": value}]}}}


def reward(pos):
    return {"dialogue_type": "PUT_MEMORY",
            "upsert": {"memory_data": {"memory_type": "REWARD", "reward_value": "POSITIVE" if pos else "NEGATIVE"}}}


CAN_ANY = {"dialogue_type": "GET_CAPABILITIES", "action_type": "ANY"}
NOOP = {"dialogue_type": "NOOP"}
ME, YOU = SP("SPEAKER"), SP("AGENT")
HERE = L(coref=True)


# ---- text form → span form -------------------------------------------------------------------------
def find(toks, words, used_from=0):
    w = tokens(words)
    for s in range(len(toks) - len(w) + 1):
        if toks[s:s + len(w)] == w:
            return s, s + len(w) - 1
    raise ValueError("span '%s' not in %s" % (words, toks))


def to_spans(v, toks, key=None):
    if isinstance(v, dict):
        out = {}
        for k, x in v.items():
            if k == "random" and isinstance(x, str):
                s, e = find(toks, x)
                out[k] = [0, [s, e]]
            elif k == "value" and isinstance(x, str):
                s, e = find(toks, x)
                out[k] = [0, [s, e]]
            else:
                out[k] = to_spans(x, toks, k)
        return out
    if isinstance(v, list):
        return [to_spans(x, toks, key) for x in v]
    if isinstance(v, str):
        if key in FIXED_KEYS or (key == "obj_text" and v.isupper()):
            return {"fixed_value": v}
        if key in SPAN_KEYS:
            s, e = find(toks, v)
            return [0, [s, e]]
    return v


def record(utt, lf, level, domain, split):
    toks = tokens(utt.split(" <SEP> ")[-1])
    lf = to_spans(lf, toks)
    return {"utterance": utt, "logical_form": lf, "format": "head_spans", "kind": "command", "level": level,
            "domain": domain, "split": split}


def main():
    from sets_frozen import FROZEN
    from sets_dev import DEV
    from sets_dev2 import DEV2
    for name, rows, split in (("frozen_test.jsonl", FROZEN, "frozen"), ("dev.jsonl", DEV, "dev"),
                              ("dev2.jsonl", DEV2, "dev")):
        seen = set()
        with open(name, "w") as out:
            for utt, lf, level, domain in rows:
                if utt in seen:
                    sys.exit("duplicate sentence: " + utt)
                seen.add(utt)
                out.write(json.dumps(record(utt, lf, level, domain, split)) + "\n")
        print(name, len(rows))


if __name__ == "__main__":
    main()
