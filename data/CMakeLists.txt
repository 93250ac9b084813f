# data/ holds shipped layouts; generators that write them are built here.
