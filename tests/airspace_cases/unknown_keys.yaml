# expect: defualts:3: unknown key 'defualts'; did you mean 'defaults'?
# expect: tubes[0].half_widht:10: unknown key 'half_widht'; did you mean 'half_width'?
defualts:
  half_width: 5
nodes:
  - {id: A, x: 0, y: 0}
  - {id: B, x: 100, y: 0}
tubes:
  - id: AB
    half_widht: 5
    from: A
    to: B
    half_width: 5
