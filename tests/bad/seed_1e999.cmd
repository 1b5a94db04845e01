seed 1e999
