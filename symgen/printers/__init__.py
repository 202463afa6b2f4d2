"""Printers turn optimized programs into source text for one target language.

Printers only print: the algebra is finished when a program reaches them. Each printer
produces a :class:`~symgen.printers.function.Function` whose strings the jinja2 templates
place.
"""
