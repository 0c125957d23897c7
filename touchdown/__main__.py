from touchdown.cli import run

run()
