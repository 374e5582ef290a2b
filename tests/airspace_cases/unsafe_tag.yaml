# expect: name:3: unsupported YAML tag tag:yaml.org,2002:python/object/apply:os.system; use a plain value
# Config is parsed, never executed.
name: !!python/object/apply:os.system ["echo owned"]
nodes:
  - {id: A, x: 0, y: 0}
  - {id: B, x: 100, y: 0}
tubes:
  - {id: AB, from: A, to: B, half_width: 5}
