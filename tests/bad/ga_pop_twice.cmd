ga pop=8 pop=9
