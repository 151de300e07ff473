"""The fast tier: the engines' work done by code generated for each knowledge base.

The reference engines (`pugu.match`, `pugu.inference`, `pugu.processing`,
`pugu.utility`, `pugu.prediction`, `pugu.cycle`) define what the
architecture computes. This package computes the same, value for value, by
writing each knowledge base's rules as Python source and running it, and
it is entered at two doors only:

* a belief closure, `pugu.fast.inference.closure` (the door:
  `pugu.inference.infer`);
* a simulated run, `pugu.fast.simulation.Runner` (the door:
  `pugu.cycle.cycles`).

Whatever it does not support it declines with one signal,
`pugu.fast.decline.Decline`, and the door runs the reference instead; any
other exception from it is a bug and propagates. Inside: the rule
generators (`rulegen`, `rulebody`, `ruletext`, `fusion`, `loop`), what
generated code calls at run time (`ruleruntime`, `loopruntime`), the typed
kinds of generated code (`kinds`), and the generated code of one knowledge
base, made on first use (`compiled`). `sources` gives the source of every
generated function, for a user to read (``pugu check --emit DIR``).
"""
