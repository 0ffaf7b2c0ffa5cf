"""The mail service on the web (issue 16)."""
