"""The digital twin of a site: event log, state = fold(events), closed-loop orchestration."""
