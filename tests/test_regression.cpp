// Image regression: small renders of the reference scenes against stored references.
