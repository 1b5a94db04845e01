ga pop=1e999
