set K2[x 1
