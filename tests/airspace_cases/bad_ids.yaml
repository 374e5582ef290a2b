# expect: nodes[0].id:7: ids may hold only letters, digits, '_' and '-', got 'A.1'
# expect: nodes[1].id:8: must be a string (quote it if you mean the text: '7'), got an integer
# expect: tubes[0].from:10: unknown node 'A'
# expect: tubes[0].to:10: unknown node '7'
defaults: {half_width: 5}
nodes:
  - {id: A.1, x: 0, y: 0}
  - {id: 7, x: 100, y: 0}
tubes:
  - {id: AB, from: A, to: '7'}
