# expect: :2: must be a mapping of keys, got a list
- id: A
- id: B
