# expect: :2: missing required key 'tubes'
nodes:
  - {id: A, x: 0, y: 0}
