bound m.head 0 0
