# expect: :4: YAML syntax error
nodes:
  - id: A
	x: 0
