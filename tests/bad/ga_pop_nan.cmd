ga pop=nan
