save model ""
