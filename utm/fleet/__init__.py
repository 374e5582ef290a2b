"""Fleet over Eclipse Zenoh: session configuration, the wire protocol, the agents' neighbour
table, and (manager engineer) the traffic manager, the recorder and fleet runs."""
