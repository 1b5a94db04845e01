set K7[x,x] 1
