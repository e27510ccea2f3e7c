# An included file with a bad param: its own file:line is named.
nodes:
  n: {type: map.noise, params: {size: -1}}
