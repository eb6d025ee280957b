from rapt.cli import entry

entry()
