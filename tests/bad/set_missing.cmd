set K2[x,z]
