#!/usr/bin/env python3
"""Validates every canonical logical form the dsl tests produce against droidlet's JSON schema.

The schema files are read from DROIDLET_DSL_SCHEMA_DIR (never copied into the project); the
span definition registered is array_and_string_span, as droidlet's parser does. Without the
variable (./droidlet test sets it) the test fails, naming it.

usage: test_schema.py DSL_TEST_EXECUTABLE FORMS_JSONL
"""
import json
import os
import subprocess
import sys
import warnings


def main():
    schema_dir = os.environ.get("DROIDLET_DSL_SCHEMA_DIR")
    if not schema_dir:
        print("FAIL: DROIDLET_DSL_SCHEMA_DIR is not set: export it to the shared dsl-schema directory "
              "(./droidlet test sets it from DROIDLET_SHARED_DIR)")
        return 1
    if not os.path.isdir(schema_dir):
        print(f"FAIL: DROIDLET_DSL_SCHEMA_DIR={schema_dir} is not a directory")
        return 1
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    test_exe, forms_path = sys.argv[1], sys.argv[2]

    import jsonschema

    env = dict(os.environ, DROIDLET_DSL_FORMS_OUT=forms_path)
    run = subprocess.run([test_exe, "[schema]"], env=env, capture_output=True, text=True)
    if run.returncode != 0:
        print(run.stdout, run.stderr)
        print("FAIL: the C++ export test failed")
        return 1

    store = {}
    for name in ("grammar_spec", "action_dict_components", "filters", "other_dialogue", "array_and_string_span"):
        with open(os.path.join(schema_dir, name + ".schema.json")) as f:
            schema = json.load(f)
        store[schema["$id"]] = schema
    root = store["grammar_spec.schema.json"]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        resolver = jsonschema.RefResolver.from_schema(root, store=store)
        validator = jsonschema.Draft7Validator(root, resolver=resolver)
        if validator.is_valid({"dialogue_type": "HUMAN_GIVE_COMMAND", "action_sequence": [{"action_type": "MODIFY"}]}):
            failures_setup = "the schema accepts an unknown action type; it was not loaded correctly"
            print("FAIL:", failures_setup)
            return 1

        failures = []
        counts = {"valid": 0, "invalid as expected": 0, "data kept valid": 0, "data invalid before and after": 0}
        with open(forms_path) as f:
            records = [json.loads(line) for line in f if line.strip()]
        for r in records:
            try:
                errors = list(validator.iter_errors(r["logical_form"]))
            except jsonschema.exceptions.RefResolutionError as e:  # the schema's own dangling refs
                errors = [e]
            valid = not errors
            if "original" in r:  # a record of droidlet's data: canonicalising must keep it valid
                if validator.is_valid(r["original"]):
                    if valid:
                        counts["data kept valid"] += 1
                    else:
                        failures.append(f'{r["name"]}: valid as given but not canonicalised: {errors[0].message[:200]}')
                else:
                    counts["data invalid before and after" if not valid else "data kept valid"] += 1
                continue
            if valid != r["expect_valid"]:
                detail = "; ".join(getattr(e, "message", str(e))[:200] for e in errors[:2]) or "schema accepts it"
                failures.append(f'{r["name"]} ({r["style"]}): expected {"valid" if r["expect_valid"] else "invalid"}: {detail}')
            else:
                counts["valid" if valid else "invalid as expected"] += 1

    print(f"{len(records)} logical forms: {counts['valid']} valid, {counts['invalid as expected']} invalid as expected "
          f"(MODIFY/DROP, conditions the schema types too narrowly, bare fixed values its oneOf rejects); "
          f"droidlet data: {counts['data kept valid']} valid after canonicalising, "
          f"{counts['data invalid before and after']} invalid as given and after")
    if len(records) < 50:
        failures.append(f"only {len(records)} forms were exported")
    for failure in failures:
        print("FAIL:", failure)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
