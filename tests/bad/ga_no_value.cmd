ga pop
