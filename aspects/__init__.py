"""The attribute engine: syn, inh, coll, circular, nta, memoisation, flush, tracing."""
