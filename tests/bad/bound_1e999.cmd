bound K1 0 1e999
