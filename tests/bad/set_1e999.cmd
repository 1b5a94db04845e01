set K2[x,z] 1e999
