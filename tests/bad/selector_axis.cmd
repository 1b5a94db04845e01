set K2[x,w] 1
