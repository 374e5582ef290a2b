# expect: nodes[2]:7: node 'spare' is not used by any tube
defaults: {half_width: 5}
nodes:
  - {id: A, x: 0, y: 0}
  - {id: B, x: 100, y: 0}
  # Declared but never reached by a tube: most likely a tube is missing.
  - {id: spare, x: 50, y: 50}
tubes:
  - {id: AB, from: A, to: B}
