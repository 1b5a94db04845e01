extend mass-mismatch 1e308
