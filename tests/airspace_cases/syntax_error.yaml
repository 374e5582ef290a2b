# expect: :5: YAML syntax error: expected ',' or '}', but got '{' (while parsing a flow mapping started on line 4)
name: broken
nodes:
  - {id: A, x: 0, y: 0
  - {id: B, x: 10, y: 0}
tubes: []
