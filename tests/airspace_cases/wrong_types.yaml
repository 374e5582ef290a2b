# expect: name:4: must be a string (quote it if you mean the text: '42'), got an integer
# expect: nodes[0].x:6: must be a number, got a string
# expect: tubes:9: must be a list, got a mapping
name: 42
nodes:
  - {id: A, x: "ten", y: 0}
  - {id: B, x: 100, y: 0}
tubes:
  AB: {from: A, to: B, half_width: 5}
