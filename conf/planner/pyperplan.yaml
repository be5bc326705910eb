name: pyperplan
