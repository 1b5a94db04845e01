eval now
