"""The mail service: a durable request queue (SQLite) and the dispatcher that hands requests to robots."""
