"""What every process of a fleet agrees on: the wire protocol (keys, payloads, cells), session
configuration, credentials, and what a receiver checks before it believes a message."""
