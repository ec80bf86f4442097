"""Cues about robots: down, added, back, or a total left."""

from __future__ import annotations

from sitetwin.nl.cue_base import AT_PLACE, Kind, R, Spec, pattern

__all__ = ["ROBOT_SPECS"]

ROBOT_SPECS: tuple[Spec, ...] = (
    # --- robots
    Spec(
        R,
        pattern(
            r"\b(?:(?<!slow\s)(?<!slowed\s)(?<!calm\s)(?<!put\s)(?<!set\s)(?<!sit\s)(?<!lay\s)"
            r"(?<!laid\s)(?<!shut\s)(?<!upside\s)(?<!written\s)(?<!wrote\s)down"
            rf"(?!{AT_PLACE})|shut\s+down"  # "down at the east wall": where it is, not a fault
            r"|out\s+of\s+(?:service|order|action|commission|power|battery|charge|juice)"
            r"|broken(?:\s+down)?|broke(?:\s+down)?|breaks?\s+down|offline|inoperable|inoperative"
            r"|unavailable|not\s+(?:be\s+)?available|no\s+longer\s+(?:be\s+)?available|damaged|malfunction(?:ing|ed|s)?"
            r"|faulty|defective|stuck|failed|fails|died|dead|lost|missing|kaput|bust|busted"
            r"|knackered|conked\s+out|on\s+the\s+blink|packed\s+(?:it\s+)?in|gave\s+up\s+the\s+ghost"
            r"|r[au]n\s+out\s+of\s+(?:power|battery|charge|juice)|not\s+charged|uncharged"
            r"|(?:battery|batteries)\s+(?:is\s+|are\s+|went\s+|ran\s+)?(?:dead|flat|empty|drained)"
            r"|(?:flat|dead|empty|drained)\s+batter(?:y|ies)"
            r"|pulled\s+(?:for|off\s+for)\s+(?:maintenance|repairs?|service|servicing|inspection)"
            r"|pulled\s+(?:off\s+site|out\s+of\s+service|from\s+service)"
            r"|(?:are|is|we're|we\s+are|we're\s+now|running)\s+short(?:\s+of)?(?=\s+\S+\s+\S)"
            r"|under\s+(?:maintenance|repair)|needs?\s+(?:a\s+)?(?:repairs?|fixing|servicing"
            r"|maintenance|a\s+service)|(?:is|are)\s+(?:both\s+|all\s+)?(?:charging|recharging)"
            r"|(?:in|out)\s+for\s+(?:repairs?|maintenance|service|servicing)"
            r"|in\s+the\s+(?:shop|workshop|garage)\b"
            r"|being\s+(?:repaired|serviced|fixed|maintained)"
            r"|not\s+(?:working|functioning|operational|running|responding)"
            r"|stopped\s+(?:working|responding)|(?:isn't|aren't)\s+(?:working|functioning|responding)"
            r"|(?:was|were|has\s+been|have\s+been|got|is|are|being)\s+(?:removed|taken\s+away"
            r"|taken\s+off\s+site|withdrawn|reassigned|sent\s+(?:away|back|elsewhere"
            r"|to\s+another\s+site)|recalled|stolen|decommissioned)"
            r"|(?:leaving|left|leave)\s+the\s+site|lose|losing|crashed|tipped\s+over|fell\s+over"
            r"|(?:back|returned)\s+to\s+(?:the\s+)?(?:depot|yard|shop|workshop|base|vendor|supplier"
            r"|factory)|sent\s+(?:off\s+|away\s+)?for\s+(?:repairs?|maintenance|servicing|service)"
            r"|out\s+of\s+use"
            r"|not\s+(?:ok|okay|usable|safe\s+to\s+use|fit\s+for\s+use)"
            r"|dropped\s+off\s+(?:the\s+)?(?:network|wifi|wi-fi|radio|comms|grid)"
            r"|(?:would|will|did|does)\s*(?:not|n't)\s+(?:re)?(?:boot|start|power\s+on)"
            r"|(?:in|en)\s+panne|out\s+of\s+function|(?:is|are|was|were|has\s+been)\s+(?:stopped"
            r"|halted|immobili[sz]ed)|(?:give|gave|giving|hand|handed|handing)\s+(?:it\s+|them\s+)?back"
            r"|(?:send|sending|sent|lend|lending|lent)\s+(?:[\w-]+\s+){0,8}?(?:over\s+)?to\s+(?:the\s+"
            r"|another\s+|a\s+different\s+|our\s+)?(?:[\w-]+\s+){0,2}(?:site|job|project))\b"
        ),
    ),
    Spec(
        Kind.ROBOT_ADDED,
        pattern(
            r"\b(?:(?:has|have|had|was|were|got|is|are|been|be)\s+(?:been\s+|being\s+)?)?"
            r"(?:added|rented|leased|hired|purchased|bought|brought\s+in|received|lent|loaned"
            r"|borrowed|borrowing|renting|hiring|leasing|on\s+loan)\b"
            r"|\b(?:we|to|please|pls)\s+add\b|\badding\b"
            r"|\b(?:was|were|been|got|get|being|be|has|have|had)\s+delivered\b"
            r"|\b(?:will\s+|to\s+)?(?:join|joins|joined|joining)\s+(?:the|our)\s+(?:team|fleet|crew)\b"
            r"|\b(?:dropped\s+off(?!\s+(?:the\s+)?(?:network|wifi|wi-fi|radio|comms|grid))"
            r"|took\s+delivery\s+of|taken\s+delivery\s+of|lent\s+us|lend(?:ing)?\s+(?:you|us))\b"
        ),
        strong=True,
    ),
    Spec(
        Kind.ROBOT_ADDED,
        pattern(
            r"\b(?:has\s+|have\s+)?(?:arrived|arrive|arrives|arriving|joined|joins|join|joining"
            r"|deployed|got|get|getting|acquired|sourced|source|sourcing|secured)\b(?!\s+(?:sent|taken|pulled|removed|stuck|broken"
            r"|damaged|stolen|recalled))|\b(?:is|are)\s+coming\b|\bon\s+(?:its|their)\s+way\b"
            r"|\b(?:showed|turned)\s+up\b|\b(?:is|are)\s+(?:now\s+)?(?:available|on\s+site|here)\b"
            r"|\b(?:will|we'll|we\s+will|we're\s+going\s+to)\s+have\b(?=[^.;]*\bon\s+site\b)"
        ),
    ),
    # "R2 fleet +1 from Leeds": more of a robot (not "+1h", a length)
    Spec(
        Kind.ROBOT_ADDED,
        pattern(
            r"(?<=[a-z0-9]\s)\+\s?(?P<v>[1-9])(?![\d.,:])(?!\s*(?:h|hrs?|hours?|mins?|minutes?|m)\b)"
        ),
        strong=True,
    ),
    # "+1 crgo bot from yard": a sign opening the note, before the robot it adds
    Spec(
        Kind.ROBOT_ADDED,
        pattern(
            r"(?:^|(?<=[\n(:;]\s)|(?<=[\n(:;]))\+\s?(?P<v>[1-9])(?![\d.,:])"
            r"(?=\s+(?!(?:h|hrs?|hours?|mins?|minutes?|m|days?|shifts?|weeks?)\b)[a-z])"
        ),
        strong=True,
    ),
    # "sprayer x2 from tomorrow", "R3 x2 now": a robot and how many of it there are
    Spec(
        Kind.ROBOT_TOTAL,
        pattern(r"(?<=[a-z0-9]\s)x\s?(?P<v>[1-9])\b(?!\s*(?:h|hrs?|hours?|mins?|minutes?|m)\b)"),
    ),
    Spec(
        Kind.ROBOT_TOTAL,
        pattern(
            r"\b(?:(?:are|is|we're|we\s+are)\s+)?down\s+to\b"
            r"|\b(?:now\s+have|have\s+now|now\s+got|there\s+are\s+now|now\s+there\s+are"
            r"|now\s+we\s+have|(?<=\bnow\s)we\s+have|(?:we're|we\s+are)\s+(?:now\s+)?(?:at|up\s+to)"
            r"|(?:we|i)\s+only\s+(?:have|got)|(?:we've|we\s+have)\s+only\s+got"
            r"|(?:we|i)\s+(?:have|got)\s+only(?=\s+(?:one|two|three|[1-9])\b))\b"
            r"(?=\s+(?:only\s+)?\S+\s+\S)"
            r"|\bonly\b(?=\s+\S+(?:\s+\S+){0,4}?\s+(?:left|remaining|remain|remains|working"
            r"|available|running)\b)"
        ),
    ),
    # "the sprayer isn't down any more", "no longer broken": up again (a bare "isn't down"
    # may only deny a fault that never was)
    Spec(
        Kind.ROBOT_BACK,
        pattern(
            r"\b(?:(?:isn't|is\s+not|aren't|are\s+not)\s+(?:down|broken|offline|out\s+of\s+(?:service"
            r"|action|order))\s+(?:any\s*more|any\s+longer)|(?:is|are)\s+no\s+longer\s+(?:down"
            r"|broken|offline|out\s+of\s+(?:service|action|order)))\b"
        ),
    ),
    Spec(
        Kind.ROBOT_BACK,
        pattern(
            r"\b(?:back(?!\s+to\s+(?:the\s+)?(?:depot|yard|shop|workshop|base|vendor|supplier"
            r"|factory))(?:\s+(?:in\s+service|online|up|in\s+action|to\s+work|on\s+site"
            r"|in\s+operation))?(?!\s+(?:in|within|after|by|at|around)\s)|repaired|fixed|working\s+again|running\s+again|(?<!acting\s)up\s+again"
            r"|online\s+again|operational(?:\s+again)?|recharged|charged\s+(?:again|up)"
            r"|fully\s+charged|available\s+again|returned(?!\s+to\s+(?:the\s+)?(?:depot|yard|shop"
            r"|workshop|base|vendor|supplier|factory))|restored|up\s+and\s+running"
            r"|in\s+service\s+again)\b"
        ),
    ),
)
