# farsight CLI
