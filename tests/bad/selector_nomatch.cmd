thaw eta1
