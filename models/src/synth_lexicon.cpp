#include "synth_lexicon.h"

#include <array>

namespace screener::synth {
namespace {

constexpr std::array<std::string_view, kFactCount> kFactNames = {
    "job",          "workplace",    "task",           "first_job",         "wage",
    "start_age",    "start_year",   "years_worked",   "retire_year",       "years_retired",
    "grad_year",    "spouse",       "spouse_rel",     "met_year",          "met_age",
    "met_where",    "married_year", "years_married",  "spouse_death_year", "child",
    "child_rel",    "child_town",   "children",       "num_children",      "grandchild",
    "grandchild_rel", "num_grandchildren", "sibling", "sibling_rel",       "num_siblings",
    "member",       "member_rel",   "member_town",    "hometown",          "town",
    "years_here",   "moved_year",   "place",          "asked_place",       "trip_year",
    "trip_days",    "store",        "meal_place",     "friend",            "weekday",
    "duration",     "clock",        "activity",       "food",              "hobby",
    "hobby2",       "hobby_detail", "hobby_years",    "show",              "show_plot",
    "movie",        "book",         "music",          "pet",               "pet_name",
    "pet_years",    "pet_he",       "pet_him",        "pet_his",           "age",
    "social_topic", "new_tech",     "tech_problem",   "pic_unit",          "pic_object",
    "pic_use",      "pic_year",     "pic_year2",      "pic_decade",        "pic_place",
    "pic_count",    "pic_people",   "married",        "widowed",           "kids",
    "nokids",       "grandkids",    "pets",           "nopets",            "been",
    "notbeen",      "siblings",     "nosiblings",     "prebirth",          "postbirth",
};

}  // namespace

int LookupFact(std::string_view name) {
  for (std::size_t i = 0; i < kFactNames.size(); ++i)
    if (kFactNames[i] == name) return static_cast<int>(i);
  return -1;
}

// ---------------------------------------------------------------------------
// Answer templates. Lower-case spoken English of older adults. Syntax in
// synth_text.h. `main` opens the answer; `more` are elaborations.
// ---------------------------------------------------------------------------
const std::vector<IntentSource>& IntentSources() {
  static const std::vector<IntentSource> kIntents = {
      // ----- greetings (low weight) -----
      {"greetings.how_are_you", 0.1, false, false, 1.6, "category:greetings",
       {"[oh,|well,|] i'm ~[fine|good|doing okay|doing pretty good|doing just fine|doing well], "
        "[thank you|thanks|thank you for asking]",
        "[well,|oh,|] not too bad, [thanks for asking|thank you|i can't complain]",
        "i'm ~[good|fine|okay|alright], how are you",
        "oh, pretty good, [a little tired|a little stiff this morning|can't complain|busy as "
        "usual]",
        "hi, i'm doing [okay|alright|fine] [i guess|today|]"},
       {}},
      {"greetings.nice_to_see_you", 0.1, false, false, 1.4, "category:greetings",
       {"oh, nice to see you too", "yes, it's ~[good|nice|lovely|wonderful] to see you again",
        "[thank you,|oh,] [same here|likewise|you too], how have you been",
        "[yes,|oh yes,] i [was looking forward to it|look forward to our talks]"},
       {}},
      {"greetings.weather", 0.15, false, false, 1.8, "",
       {"[oh,|well,|] it's [raining again|kind of cloudy|sunny and warm|pretty cold|a little gray|"
        "windy]",
        "it's ~[nice|beautiful|lovely|pleasant] [today|out], [not too hot|a little chilly|for a "
        "change]",
        "[oh,|] [not so good|pretty good|gray and wet], [typical|you know how it is] [for this time "
        "of year|around here]"},
       {"we had [a lot of rain|some snow|a big wind storm|a few nice days] [last week|the other "
        "day|yesterday]",
        "i like it when it's [warm|sunny|not too hot|not raining]",
        "i [went out|walked] {to store} [and it was|earlier and it was] [nice|cold|wet|okay]",
        "[they say|the weather man says] it's [going to rain|going to be nice|going to warm up] "
        "[this weekend|tomorrow|later]",
        "[my knees|my joints] [can tell|always know] when it's going to rain"}},
      {"greetings.how_was_weekend", 0.5, true, false, 2.4, "activity_check.yesterday",
       {"it was [nice|good|quiet|busy], [i|we] went {to store}",
        "[pretty quiet,|not much going on,] i [stayed home|watched {show}|did some {hobby}]",
        "{child} came over {on weekday} {?kids}",
        "[oh,|] [it was|the weekend was] ~[nice|good|lovely|pleasant], [thank you|i went to "
        "church|we had company]"},
       {}},
      {"greetings.anything_new", 0.35, true, false, 2.2, "category:greetings",
       {"[oh,|well,] not much, [same old thing|same old same old|just the usual]",
        "[well,|] {grandchild} [had a birthday|graduated|came to visit] {?grandkids}",
        "i [got a new|bought a] ^[chair|rug|lamp|phone|tv] [last week|the other day]",
        "[not really,|no,] [nothing new|not much new] [here|with me], [i'm just|just] [keeping "
        "busy|taking it easy]"},
       {}},
      {"category:greetings", 0.1, false, false, 1.6, "",
       {"[oh,|] [hi,|hello,] [i'm fine|i'm good|nice to see you]",
        "[oh,|well,] [i'm|things are] [doing okay|pretty good], [thank you|thanks]"},
       {"[my knees are|my back is|my hip is] [bothering me a little|a little sore] but [otherwise|"
        "other than that] i'm fine",
        "the weather has been ~[nice|good|lovely|beautiful|pleasant]",
        "i [slept|didn't sleep] [pretty good|so well] last night",
        "{spouse} is doing fine too {?married}", "i just got back {from store}",
        "i had my coffee [already|and my breakfast]",
        "[i've been|i was] [busy|pretty busy] [this week|lately] with ^[appointments|the yard|"
        "the house]"}},
      // ----- tech (low weight) -----
      {"tech.hear_me", 0.15, false, false, 1.4, "category:tech",
       {"yes, i can hear you [fine|okay|just fine|pretty good]",
        "[yeah,|yes,] [you're coming through|it sounds] [clear|fine|good]",
        "[a little|kind of] [faint|quiet], [could you|can you] talk [louder|a little louder]",
        "yes, [the sound is|everything is] [fine|okay] [now|today]"},
       {}},
      {"tech.problem_start", 0.3, true, false, 2.0, "category:tech",
       {"[oh,|] [i think|it] started [just now|a few minutes ago|yesterday|last week]",
        "it's been [doing that|like that] [since this morning|for a while|off and on]",
        "i don't know, it just [started|happened] {on weekday}"},
       {"{child} [looked at it|tried to fix it] {?kids}",
        "i [unplugged|restarted] the ^[computer|router|box] [but|and] it [didn't help|helped a "
        "little]"}},
      {"tech.opinion_new_tech", 0.3, false, false, 2.4, "category:tech",
       {"oh, {new_tech} [is|seems] [okay|alright|pretty handy|confusing]",
        "[i don't really use|i've never tried|i use] {new_tech} [much|very often|that much|]",
        "[i think|well,] it's ~[nice|good|handy|useful|convenient] for [the young people|keeping in "
        "touch|the grandkids]"},
       {"{grandchild} [showed me|helps me with] [how to use it|it] {?grandkids}",
        "it's [too complicated|a little complicated|easy enough] for me",
        "i [like|prefer] [the old way|talking on the phone|writing letters]",
        "[everybody|all my friends] [seems to|] [have|use] it [now|these days]"}},
      {"tech.with_computer", 0.25, false, false, 2.0, "category:tech",
       {"oh, [not very good|so-so|pretty good|okay], [i get by|i'm learning|i do email]",
        "i [can do|know how to do] [email|the basics|a little bit], [that's about it|not much "
        "else]",
        "[pretty good,|not bad,] i [used one at work|took a class|practice every day]"},
       {}},
      {"tech.used_computer", 0.4, true, false, 1.8, "category:tech",
       {"yes, i [checked my email|looked up some things|played solitaire] [yesterday|this "
        "morning|the other day]",
        "[not much,|no, not really,] [i've been busy|i don't use it much]",
        "i [was on it|used it] {on weekday} [to pay bills|for email|to look at pictures]"},
       {}},
      {"tech.internet_use", 0.3, false, false, 2.0, "category:tech",
       {"mostly [email|the news|the weather|looking up recipes|facebook] [and|i guess|]",
        "i look up [things|recipes|the weather|old friends|my family tree]",
        "[oh,|] [the news|shopping|pictures of the grandkids], [mostly|and email]"},
       {}},
      {"tech.setup_help", 0.3, true, false, 1.8, "category:tech",
       {"{child} set it up for me {?kids}",
        "[my grandson|my granddaughter|a young man from the study] [set it up|helped me]",
        "i did it [myself|by myself] [with the instructions|mostly]"},
       {}},
      {"tech.restart", 0.15, false, false, 1.3, "category:tech",
       {"[yes,|no,] [i did|i tried that|not yet], [it didn't help|it's working now|i'll try]",
        "[okay,|alright,] [let me try|i'll do that] [now|in a minute]"},
       {}},
      {"category:tech", 0.2, false, false, 1.8, "",
       {"[oh,|well,] [i'm not very good with|i don't understand] [these things|computers|all "
        "this]",
        "[yes,|okay,] [it's working|it seems fine] [now|i think]"},
       {"the ^[screen|picture|sound] [froze|went out|was fuzzy] [last time|a couple of times]",
        "{child} [helps me|has to help me] with it {?kids}",
        "[technology|all this technology] [changes so fast|is something else]",
        "i [call|have to call] [the help line|my grandson] [sometimes|when it breaks]",
        "i [use|mostly use] it for [email|the news|pictures]"}},
      // ----- activity check (high weight, episodic recall) -----
      {"activity_check.yesterday", 1.0, true, false, 3.4, "",
       {"[well,|oh,|] yesterday [i|we] went {to store} [in the morning|in the afternoon|after "
        "lunch|early]",
        "[let's see,|let me think,|] yesterday [was a busy day|was pretty quiet|i didn't do much]",
        "i [went|drove] {to store} [and got|to pick up] ^[some groceries|a few things|my "
        "prescription|some milk and bread]",
        "[in the morning|first thing] i went {activity} {with friend}",
        "i [stayed home|was home most of the day] and [did some cleaning|watched {show}|did some "
        "{hobby}|did the laundry]",
        "we had [lunch|dinner|breakfast] {with friend} {at meal_place}"},
       {"[then|after that|and then] i came home and [had lunch|took a nap|read the paper|watched "
        "{show}]",
        "in the afternoon i did some {hobby}",
        "{child} called [in the evening|after dinner|around supper time] {?kids}",
        "i [went to bed|turned in] [early|around ten|after the news]",
        "i [picked up|bought] ^[some groceries|a birthday card|some stamps|a new pair of shoes]",
        "it was ~[nice|good|pleasant|lovely] [out|outside], so i [walked|went for a walk] "
        "[around the block|in the park|a little]",
        "{spouse} and i watched {show} [after dinner|in the evening] {?married}",
        "i had a [doctor's|dentist|hair] appointment [in the morning|at ten|after lunch]",
        "we [played cards|played bingo|had coffee] {at store}",
        "i [fixed|made] {food} for [dinner|supper|lunch]",
        "i [talked|visited] {with friend} [for a while|on the phone|over coffee]",
        "i got up {at clock} [like always|as usual|]"}},
      {"activity_check.anything_else", 0.9, true, false, 2.4, "activity_check.yesterday",
       {"[no,|not really,|well,] [that was about it|i think that was it|that's about all]",
        "[oh,|yes,] i [also|] went {to store} [after that|later on|in the afternoon]",
        "i did some {hobby} [for a while|in the evening|a little bit]",
        "[let's see,|hmm,] i [called|talked to] {child:o} {?kids}"},
       {}},
      {"activity_check.go_outside", 0.8, true, false, 2.6, "",
       {"yes, i went {to store} {on weekday}",
        "[yes,|oh yes,] i [go|went] {activity} [most days|every morning|a couple of times]",
        "[not much,|no, not really,] it's been [too cold|too rainy|too hot] [out|lately]",
        "i [walked|went out] [to the mailbox|around the block|in the garden] [this morning|"
        "yesterday]"},
       {"it was ~[nice|good|pleasant|refreshing] to get out",
        "i [sat|sat outside] on the ^[porch|patio|deck] [for a while|and read]",
        "my ^[legs|knees|hip] [get|get a little] tired [so|but] i [take it slow|go slow]",
        "{with friend} we went [for coffee|to lunch] [after|afterwards]",
        "[i try to|i like to] get out [every day|when it's nice|as much as i can]"}},
      {"activity_check.how_long_out", 0.9, true, false, 2.2, "",
       {"oh, [about|maybe|probably] {duration}",
        "[i think|i'd say] {duration}, [not too long|maybe a little more]",
        "we were gone {duration} [i guess|or so|]",
        "[not long,|just a short time,] {duration} [or so|maybe]"},
       {"[then|after that] i [came home|was tired] [and rested|and had lunch]",
        "it [took|takes] a while [to find parking|with the traffic|because i walk slow]",
        "we [stopped|stopped off] {at store} on the way [home|back]",
        "i [got back|was home] [before lunch|by noon|around three]"}},
      {"activity_check.like_activity", 0.5, false, false, 2.8, "",
       {"[well,|oh,] i like [being outside|the fresh air|the exercise|seeing people]",
        "it [keeps|helps keep] me [active|moving|young|busy]",
        "[it's|it is] ~[relaxing|nice|fun|peaceful|good exercise]"},
       {"i've been [doing it|going] [for years|since i retired|since i was young]",
        "{friend} [goes|comes] with me [sometimes|most of the time]",
        "[my doctor|the doctor] [says|said] it's good for me",
        "you [meet|see] ~[nice|friendly|interesting|wonderful] people",
        "it [gets|gets me] out of the house"}},
      {"activity_check.like_it", 0.5, false, false, 2.4, "activity_check.like_activity",
       {"[oh,|well,] [it was|it's] just ~[nice|fun|relaxing|pleasant|enjoyable]",
        "i [liked|enjoyed] [being with|seeing] {friend:o}",
        "[the people were|the company was|the food was|the weather was] ~[nice|good|great|"
        "wonderful]"},
       {}},
      {"activity_check.how_often", 0.4, false, false, 2.0, "activity_check.like_activity",
       {"[about|maybe] [twice|three times|once] a week",
        "[every day|most days] [if the weather is good|when i can]",
        "[not as much as|not as often as] i used to"},
       {}},
      {"activity_check.who_with", 0.5, false, false, 2.0, "activity_check.like_activity",
       {"[usually|mostly] {with friend}",
        "[by myself|alone] [mostly|usually], [i like it that way|sometimes with {friend:o}]",
        "{with spouse} {?married}",
        "with [a group from church|some ladies from the senior center|the neighbors]"},
       {}},
      {"activity_check.start_working", 1.0, true, false, 3.2, "category:occupation",
       {"i started working {when i was start_age}",
        "[oh,|well,] my first job was {in start_year}, {i was start_age}",
        "[let's see,|gosh,] i [started|got my first job] {in start_year}",
        "{i was start_age} when i [started|got my first job]",
        "right out of [high school|school], {in start_year}",
        "[oh,|] i started [real|pretty] young, [babysitting|picking berries|working on the farm|"
        "delivering papers|at the drugstore]"},
       {"i [worked|was working] {at first_job}", "i made {wage}",
        "then i was {job} [later on|after that|after i got married]",
        "my [dad|mother|uncle] [got me the job|helped me get the job|worked there too]",
        "it was [hard work|a lot of work|good money back then|fun]",
        "i [gave|had to give] [most of|half of] the money to my [folks|mother]"}},
      {"activity_check.plans_tomorrow", 0.6, false, false, 2.2, "",
       {"[oh,|well,] tomorrow i [have to|need to|want to] go {to store}",
        "[nothing much,|not much,] [just|maybe] [stay home|some cleaning|the usual]",
        "[i think|] i have [a doctor's appointment|my hair appointment|bridge club] [tomorrow|in "
        "the morning]"},
       {"{child} [might|is going to] come by {?kids}",
        "i [might|want to] go {activity} if the weather is ~[nice|good|okay]",
        "[and then|after that] i'll [probably|] [watch {show}|do some {hobby}|take it easy]"}},
      {"activity_check.morning_routine", 0.4, false, false, 2.8, "",
       {"i get up {at clock} and [have my coffee|make breakfast|read the paper]",
        "[well,|oh,] first i [have my coffee|take my pills|feed {pet_name:o}]",
        "[usually|most mornings] i [read the paper|do the crossword|watch the news]"},
       {"then i [get dressed|do my exercises|make the bed]",
        "[sometimes|a couple days a week] i go {activity}",
        "i [like|have] [oatmeal|toast and eggs|a bowl of cereal] for breakfast",
        "i [take it slow|don't rush] in the morning [now|these days]"}},
      {"category:activity_check", 0.7, true, false, 2.6, "activity_check.yesterday",
       {"[well,|oh,] i [went|go] {to store} [sometimes|the other day]",
        "[let's see,|] i [did some|was doing] {hobby} [and|and some] [cleaning|reading]"},
       {}},
      // ----- living situation -----
      {"living_situation.who_lives_with", 0.4, false, false, 2.2, "category:living_situation",
       {"[just|it's just] me and {spouse} {?married}",
        "i live [by myself|alone] [now|since {spouse} passed] {?widowed}",
        "[it's just|] me and {!pet_name}, my {pet} {?pets}",
        "[just us two,|] {spouse} and me [and|and the] {pet} {?married} {?pets}"},
       {"[my daughter|my son|{child}] [comes by|checks on me] [every day|a lot] {?kids}",
        "it's [quiet|a little lonely] [sometimes|but i manage]"}},
      {"living_situation.how_long_lived", 0.6, true, false, 2.2, "category:living_situation",
       {"[oh,|] {years_here} years, [i think|about|]", "[we|i] moved here {in moved_year}",
        "[a long time,|quite a while,] {years_here} years [now|i guess]"},
       {"before that [we|i] lived {in hometown}", "we raised the kids [here|in this house] {?kids}",
        "[we|i] bought [it|the place] [new|from an old couple]"}},
      {"living_situation.neighborhood", 0.35, false, false, 2.6, "category:living_situation",
       {"it's ~[nice|quiet|pleasant|friendly|peaceful]",
        "[the neighbors|our neighbors] are [nice|friendly|good people|mostly young families]"},
       {"there's ^[a park|a little store|a bus stop|a school] [nearby|close by|down the street]",
        "it's [close to|near] {store}",
        "it [has changed|changed] a lot [since we moved in|over the years]"}},
      {"living_situation.grew_up", 0.5, true, false, 2.8, "category:living_situation",
       {"i grew up {in hometown}", "[oh,|] {in hometown}, [on a farm|in a little town|in the city]",
        "[well,|] i was born {in hometown} [and grew up there|but we moved around]"},
       {"my [dad|father] [worked|was] [for the railroad|on the farm|at the mill|in a factory]",
        "we [moved|came] [out here|to oregon] {in moved_year}",
        "i had {num_siblings} brothers and sisters {?siblings}",
        "[it was|we had] a ~[nice|happy|hard|simple] [childhood|life]",
        "we didn't have [much money|a lot|much] but we [were happy|got by]"}},
      {"living_situation.like_home", 0.3, false, false, 2.4, "category:living_situation",
       {"[i like|i love] [the garden|the yard|the view|the kitchen|the big windows]",
        "it's [comfortable|cozy|easy to keep up|close to everything]"},
       {}},
      {"category:living_situation", 0.4, false, false, 2.4, "",
       {"[oh,|well,] it's [a nice place|home|comfortable]",
        "i [like it here|like where i live] [a lot|pretty well]"},
       {"it's [close to|near] {store}", "[the neighbors|my neighbors] are ~[nice|friendly|good]",
        "i [have|keep] a little ^[garden|flower bed|bird feeder] [out back|in the yard]",
        "[the stairs|the yard] [are getting|is getting] [hard|to be a lot] for me",
        "we've been [here|in this house] {years_here} years"}},
      // ----- travel -----
      {"travel.been_to_place", 0.5, true, false, 2.4, "category:travel",
       {"yes, we went {to place} {in trip_year} {?been}",
        "[oh yes,|yes,] [a couple of times|once|several times] {?been}",
        "no, i've never been {to asked_place} {?notbeen}",
        "[no,|not yet,] but [i'd like to|i always wanted to] {?notbeen}"},
       {}},
      {"travel.favorite_trip", 0.7, true, false, 3.0, "category:travel",
       {"[oh,|] [probably|i think] [when we went|the time we went] {to place}",
        "we [took a trip|went] {to place} {in trip_year}", "[my favorite was|i loved] {place}"},
       {}},
      {"travel.travel_plans", 0.4, false, false, 2.2, "category:travel",
       {"[no,|not really,] [not right now|we're staying home|i don't travel much anymore]",
        "[maybe|we might go] {to place} [this summer|in the fall|for christmas]",
        "[i'm going to|i might] visit {child:o} {in child_town} {?kids}"},
       {}},
      {"travel.how_get_there", 0.7, true, false, 2.0, "category:travel",
       {"we [drove|flew|took the train|took the bus]", "{child} [drove|took] me {?kids}",
        "[my friend|{friend}] gave me a ride"},
       {}},
      {"travel.who_went_with", 0.6, true, false, 2.2, "category:travel",
       {"{with spouse}", "with [a group|a tour group|some friends|my sister]",
        "{with friend} [and her husband|and some others|]"},
       {}},
      {"travel.abroad", 0.5, true, false, 2.4, "category:travel",
       {"[yes,|oh yes,] [we went to|i've been to] [europe|mexico|canada|england|germany] {in "
        "trip_year}",
        "[no,|not really,] [just canada|just mexico|never did]"},
       {}},
      {"category:travel", 0.6, true, false, 2.8, "",
       {"[oh,|well,] we [went|used to go] {to place} [a lot|a few times|once]",
        "[we|i] [traveled|got around] [quite a bit|some] [when i was younger|before]"},
       {"we saw ~[beautiful|pretty|amazing|wonderful|spectacular] ^[scenery|mountains|beaches|"
        "old churches]",
        "we [stayed|were there] [for|for about] {trip_days} days",
        "we went {with spouse}",
        "we [drove|flew|took the train|took a bus tour]",
        "the [food was|weather was|people were] ~[good|wonderful|great|fantastic]",
        "[that was|it was] {in trip_year}",
        "i [don't|can't] travel [much|like that] anymore"}},
      // ----- entertainment -----
      {"entertainment.seen_shows", 0.8, true, false, 2.6, "category:entertainment",
       {"i [watched|saw] {show} [last night|the other night|on sunday]",
        "[oh,|] [mostly|just] {show} [and the news|], [i watch that every night|]",
        "[not really,|no,] [nothing special|i don't watch much tv]"},
       {}},
      {"entertainment.show_about", 0.9, true, false, 2.6, "category:entertainment",
       {"it's about {show_plot}", "[oh,|well,] [it's|they have] {show_plot}, [you know|and|]",
        "[i don't|i can't] remember [exactly|the details], [something about|but it was about] "
        "{show_plot}"},
       {}},
      {"entertainment.watch_show", 0.4, false, false, 2.0, "category:entertainment",
       {"yes, i [watch|love|like] it [every night|every week|sometimes]",
        "[no,|not really,] [i don't care for it|i never got into it|i don't watch much tv]"},
       {}},
      {"entertainment.think_of_show", 0.6, false, false, 2.2, "category:entertainment",
       {"i [liked|loved|enjoyed] it", "it was [okay|alright|pretty good|a little silly]"}, {}},
      {"entertainment.favorite_movie", 0.6, true, false, 2.2, "",
       {"[oh,|] {movie}, [i think|probably|i guess]", "i [always|really] liked {movie}"},
       {"[i've seen it|we saw it] [a dozen times|many times|at the drive-in]",
        "[the music|the songs|the story|the actors] [is|was] ~[wonderful|great|beautiful]",
        "they don't make movies like that anymore"}},
      {"entertainment.read_books", 0.7, true, false, 2.4, "",
       {"[i'm|i've been] reading {book}", "[not lately,|no,] my eyes [aren't so good|get tired]",
        "[yes,|oh yes,] i [just finished|got] {book} [from the library|from my daughter]"},
       {"i [read|like to read] [before bed|in the afternoon|every day]",
        "[it's|it was] ~[good|interesting|exciting|fascinating]",
        "i [belong to|go to] a book club {at store}"}},
      {"entertainment.music", 0.3, false, false, 2.0, "",
       {"[i like|mostly] {music}", "[oh,|] {music}, [the old stuff|what i grew up with]"},
       {"i [listen|listen to it] on the radio [in the car|in the kitchen]",
        "we used to go dancing [on saturdays|at the grange hall]"}},
      {"category:entertainment", 0.6, true, false, 2.4, "",
       {"[oh,|well,] i [watch|like] {show}", "[mostly|just] {show} [and the news|]"},
       {"it's about {show_plot}",
        "[i|we] [watch|always watch] it [every night|every week|with {spouse:o}]",
        "i [like|really like] the ^[host|music|actors|stories]",
        "[it's|that's] ~[good|fun|entertaining|interesting|educational]",
        "there's [nothing good|too much violence|too many commercials] on tv [these days|"
        "nowadays]",
        "i [don't|never] miss it"}},
      // ----- social -----
      {"social.opinion_social_topic", 0.6, false, false, 3.2, "",
       {"[well,|oh,] {social_topic} [is|is a] [a mess|a real problem|complicated|hard to say]",
        "i think [it's|they're] [going too far|not doing enough|doing the best they can]",
        "[i don't know,|] [i don't follow it|i try not to think about it] [much|too much]"},
       {"[back in my day|when i was young] [things were different|we didn't have that]",
        "[the young people|people today] [don't|just don't] [understand|care]",
        "[i read about it|i saw it] [in the paper|on the news|on tv]",
        "{child} and i [argue|talk] about it [sometimes|a lot] {?kids}",
        "[it's|that's] ~[sad|terrible|a shame|unfortunate|worrisome]",
        "[somebody|they] [ought to|should] [do something|fix it]",
        "[everybody|everyone] has [an opinion|their own ideas] about it"}},
      {"social.anyone_visit", 0.8, true, false, 2.4, "category:social",
       {"{child} came [by|over] {on weekday} {?kids}",
        "[my friend|{friend}] [came over|stopped by] [for coffee|for lunch|to play cards]",
        "[no,|not really,] [it's been quiet|nobody lately]"},
       {}},
      {"social.familiar_faces", 0.8, true, false, 2.4, "category:social",
       {"i [saw|ran into] {friend:o} {at store}",
        "[oh,|yes,] i [ran into|saw] [a lady from church|an old neighbor|someone from work] {at "
        "store}"},
       {}},
      {"social.dinner_where", 0.9, true, false, 2.2, "category:social",
       {"[at home,|i ate at home,] i made {food}", "we [went|went out] {to meal_place}",
        "[over|] {at meal_place} {with friend}"},
       {"i had {food}", "it was ~[good|nice|delicious|tasty]"}},
      {"social.see_friends", 0.4, false, false, 2.2, "category:social",
       {"[oh,|] [about|maybe] [once a week|every couple of weeks|not as much as i'd like]",
        "[we|the girls and i] [get together|meet] [every tuesday|for lunch|at church]"},
       {}},
      {"social.phone_calls", 0.8, true, false, 2.0, "category:social",
       {"[yes,|oh yes,] i talked to {child:o} {on weekday} {?kids}",
        "{friend} called me [yesterday|the other day|last night]",
        "[not really,|no,] [nobody called|just the doctor's office]"},
       {}},
      {"social.clubs", 0.3, false, false, 2.2, "category:social",
       {"[yes,|oh yes,] i [go to|belong to] [a bridge club|the garden club|a church group|the "
        "senior center]",
        "[no,|not anymore,] [i used to|we used to belong to] [the elks|the grange|a bowling "
        "league]"},
       {}},
      {"social.gatherings", 0.7, true, false, 2.4, "category:social",
       {"we had a [birthday party|family dinner|potluck] {on weekday}",
        "[not lately,|no,] [it's been quiet|not since christmas]",
        "i went to [a party|a potluck|a wedding|a funeral] {at store}"},
       {}},
      {"category:social", 0.6, true, false, 2.4, "",
       {"[well,|oh,] i [see|saw] {friend:o} [now and then|last week]",
        "[we|i] [get together|got together] with [friends|the neighbors] [sometimes|a lot]"},
       {"we [had|made] {food}", "we [played cards|talked|had coffee] [for hours|all afternoon]",
        "[she's|he's|they're] [lived|been] [here|around here] [for years|a long time]",
        "it's ~[nice|good|important|wonderful] to [see people|have friends]",
        "[a lot of|most of] my friends [have passed|moved away] [now|already]",
        "{friend} [and i|] [go back|have been friends] [a long way|for years]"}},
      // ----- picture (description: content units) -----
      {"picture.what_see", 0.9, false, true, 3.6, "",
       {"[well,|oh,|let's see,] [i see|there's] {pic_unit}",
        "[it looks like|looks like] {pic_unit}",
        "[we got a picture,|oh, a picture,] [gosh,|] [it looks like|there's] {pic_unit}"},
       {"[and|] [there's|i see] {pic_unit}", "{pic_unit} [over there|in the back|on the side|in "
                                               "front]",
        "[and|] [it looks like|looks like] {pic_unit}", "[and|also] {pic_unit}",
        "[they're|the people are] [all dressed up|wearing hats|wearing old clothes]",
        "[it must be|it's probably] [an old picture|from a long time ago|a special day]"}},
      {"picture.when_taken", 0.7, false, false, 2.4, "",
       {"[oh,|] [probably|i'd say|i'd guess] {around pic_year}, [or something|maybe|i think]",
        "this picture was probably {pic_year} or something, or {pic_year2}",
        "[it looks like|must be] {pic_decade}",
        "[by the clothes,|from the way they're dressed,] [i'd say|maybe] {pic_decade}"},
       {"[because|you can tell by] [the clothes|the hats|the cars|the dresses]",
        "[that's|it's] [before|around] [the war|my time|when my parents were young]",
        "my [mother|grandmother|parents] had [a picture|pictures] like that"}},
      {"picture.where_taken", 0.7, false, false, 2.4, "",
       {"[i think|maybe|it looks like] {pic_place}",
        "[somewhere|probably] [back east|in the midwest|out west|in europe], [i'd say|maybe]"},
       {"[it looks like|you can see] ^[the mountains|a river|the ocean|a big city|farm country] "
        "[in the back|behind them]",
        "[there's|i see] {pic_unit}"}},
      {"picture.how_many_fit", 0.6, false, false, 2.0, "",
       {"[oh,|] [maybe|i'd say|probably] {pic_count}, [i guess|or so|]",
        "[gosh,|] [a lot,|quite a few,] [maybe|probably] {pic_count}"},
       {"[if they|] [squeeze|squeezed] in [tight|together]",
        "[it's|it looks] [pretty big|kind of small|pretty crowded]",
        "[we used to|we'd] [pile|squeeze] [six|eight] kids in the back of the car"}},
      {"picture.time_period", 0.8, true, false, 3.0, "",
       {"oh, i wasn't born yet, [my parents|my grandparents] [were|would have been] [young|kids] "
        "then {?prebirth}",
        "[that's|that was] before my time {?prebirth}",
        "i was [a little girl|a little boy|a kid|in school|working] [then|back then] {in hometown} "
        "{?postbirth}",
        "[back then|at that time] i was [just a kid|in school|working|raising the kids] "
        "{?postbirth}"},
       {"we [didn't have|had] [much money|a car|a radio|electricity] [back then|then]",
        "my [dad|father] [worked|was working] [on the farm|at the mill|for the railroad]",
        "[we|i] [walked|rode the bus] to school",
        "[it was|times were] [hard|simpler|different] [then|back then]",
        "we lived {in hometown} [then|at that time]"}},
      {"picture.who_people", 0.7, false, false, 2.2, "",
       {"[maybe|probably|it looks like] {pic_people}",
        "[a family,|some friends,|workers,] [i guess|maybe|on an outing]"},
       {"[they look|they all look] [happy|serious|tired|proud]", "[there's|i see] {pic_unit}"}},
      {"picture.happened_before", 0.7, false, false, 2.2, "",
       {"[maybe|i guess|probably] they [just got there|were getting ready|had a picnic|were "
        "working]",
        "[someone|the photographer] [told them|asked them] to [line up|stand still|smile]"},
       {"[there's|i see] {pic_unit}", "[they|everybody] [look|looks] [tired|happy|excited]"}},
      {"picture.feeling", 0.4, false, false, 2.0, "",
       {"it makes me feel [happy|nostalgic|a little sad|good]",
        "[oh,|] it [reminds me of the old days|brings back memories]"},
       {"[things were|life was] [simpler|slower|harder] then",
        "[i miss|you miss] [those days|the old days|the people]"}},
      {"picture.object_used", 0.6, false, false, 2.2, "",
       {"[i think|probably|i guess] [it was for|they used it for] {pic_use}",
        "[oh,|] that's for {pic_use}, [we had one|my mother had one] [when i was a kid|]",
        "the {!pic_object}? [that was for|for] {pic_use}"},
       {"[we|my grandma] had ^[one of those|one just like it] [on the farm|in the kitchen]",
        "[they|you] [don't|never] see those anymore"}},
      {"picture.remind", 0.7, true, false, 2.8, "",
       {"[yes,|oh yes,] it reminds me of [my grandparents' farm|our family trips|when i was "
        "little]",
        "[it looks like|that looks like] my [uncle|grandfather|aunt|father] [lou|frank|emma|bud]",
        "[not really,|no,] [not much|i don't think so]"},
       {"we [used to|would] [go|drive] [out there|to the farm|to the beach] [every summer|on "
        "sundays]",
        "my [mother|grandmother] had ^[one of those|a dress like that|a stove like that]",
        "we lived {in hometown} [then|in those days]"}},
      {"category:picture", 0.7, false, false, 2.4, "picture.what_see",
       {"[well,|oh,] [i see|there's] {pic_unit}", "[it looks like|looks like] {pic_unit}"}, {}},
      // ----- occupation (high weight) -----
      {"occupation.what_work", 0.8, true, false, 3.0, "category:occupation",
       {"i was {job} [for|for about] {years_worked} years", "i worked {at workplace}, i was {job}",
        "[mostly|well,] i was {job}", "i was {job} {at workplace} [for years|a long time|]"},
       {}},
      {"occupation.occupation_like", 0.8, false, false, 3.0, "category:occupation",
       {"oh, [i liked it|i loved it|it was okay|it was hard], [most of the time|for the most part|"
        "]",
        "it was ~[good|nice|rewarding|interesting|satisfying] work",
        "[well,|] there was a lot of ^[responsibility|work|paperwork|overtime]"},
       {}},
      {"occupation.how_long_job", 0.9, true, false, 2.6, "category:occupation",
       {"[oh,|] {years_worked} years, [i think|about|more or less]",
        "i was there {years_worked} years [until i retired|about|]",
        "[i started|i was there] {in start_year} and [retired|left] {in retire_year}"},
       {}},
      {"occupation.retire", 0.9, true, false, 2.6, "category:occupation",
       {"i retired {in retire_year}", "[i've been retired|it's been] {years_retired} years [now|"
                                       "already]",
        "[oh,|] {in retire_year}, [i think|i believe|]"},
       {"[since then|now] i [do|have time for] {hobby}",
        "i [miss|don't miss] the ^[people|work|routine]",
        "they [gave me|had] a ^[party|luncheon|dinner] [when i left|]"}},
      {"occupation.enjoy_most_job", 0.7, false, false, 2.6, "category:occupation",
       {"[the people,|the kids,|the customers,|my coworkers,] [i think|mostly|definitely]",
        "i [liked|enjoyed] {task}",
        "[it was|i liked that it was] [different every day|never boring|a challenge]"},
       {}},
      {"occupation.get_into", 0.8, true, false, 2.8, "category:occupation",
       {"my [father|mother|uncle|aunt] [did that too|was in it] [and|so] [i just followed|i got "
        "interested]",
        "[well,|] there was [an opening|a job opening|an ad in the paper] {in start_year}",
        "i [went to school for it|took some classes|just fell into it]"},
       {}},
      {"occupation.enjoy_school", 0.6, true, false, 2.6, "",
       {"[oh yes,|yes,|i did,] i [liked|loved|enjoyed] school, [especially|mostly] [math|reading|"
        "history|english|spelling]",
        "[not really,|not so much,] i [wanted to work|liked being outside|was shy]",
        "i went to school {in hometown}"},
       {"i [graduated|finished high school] {in grad_year}",
        "i [walked|rode the bus|rode a horse] to school",
        "[my teacher|my favorite teacher] was [mrs. johnson|miss miller|mr. brown]",
        "[we|there] [had|were] [twenty|thirty|just a few] kids in my class",
        "i [wanted|always wanted] to go to college but [we couldn't afford it|i got married]"}},
      {"category:occupation", 0.8, true, false, 3.0, "",
       {"[well,|oh,] i was {job} {at workplace}", "i was {job} [for years|a long time|most of my life]"},
       {"i [did|was doing] {task} [mostly|every day|all day]", "i [started|started there] {in "
                                                                 "start_year}",
        "i retired {in retire_year}",
        "[i liked|i loved|i enjoyed] the ^[people|work|customers|kids] [there|]",
        "before that i [worked|was working] {at first_job}",
        "it was [hard work|long hours|a good job|steady work]",
        "[my boss|the boss] was [a nice man|tough|good to me]",
        "i worked there {years_worked} years",
        "[we|i] [had|got] [good benefits|a pension|a gold watch] [when i retired|at the end]"}},
      // ----- hobbies -----
      {"hobbies.type_hobby", 0.5, false, false, 2.4, "category:hobbies",
       {"[mostly|i do] {hobby_detail}",
        "[oh,|] [all kinds,|a little of everything,] [but mostly|especially] {hobby_detail}"},
       {}},
      {"hobbies.any_hobbies", 0.4, false, false, 2.6, "category:hobbies",
       {"[yes,|oh yes,] i [like|enjoy|do] {hobby} [and|and some] {hobby2}",
        "{hobby}, [mostly|i guess]", "[well,|] i [do|like] {hobby}, [and i read|and i walk|]"},
       {}},
      {"hobbies.how_long_hobby", 0.7, true, false, 2.4, "category:hobbies",
       {"[oh,|] [since i was|ever since i was] [a girl|a kid|a teenager|young]",
        "[about|maybe|] {hobby_years} years",
        "[since i retired|after i retired] {in retire_year}"},
       {}},
      {"hobbies.learn_hobby", 0.7, true, false, 2.4, "category:hobbies",
       {"my [mother|grandmother|dad|aunt] taught me", "i [took a class|learned it] {at store}",
        "i taught myself [from books|out of a book|watching tv]"},
       {}},
      {"hobbies.free_time", 0.4, false, false, 2.6, "category:hobbies",
       {"i do {hobby} [and|and i] [read|watch tv|go {activity}]",
        "[oh,|well,] [mostly|i like] {hobby}, [and|] {hobby2}"},
       {}},
      {"hobbies.something_new", 0.3, false, false, 2.0, "category:hobbies",
       {"[oh,|] i'd like to learn [the piano|spanish|to paint|the computer better]",
        "[not really,|no,] i'm [too old|pretty set in my ways] [for that|now]"},
       {}},
      {"category:hobbies", 0.5, false, false, 2.6, "",
       {"[well,|oh,] i [like|do] {hobby}", "[mostly|i do] {hobby_detail}"},
       {"i [made|did] ^[a quilt|a birdhouse|some scarves|a painting] [for|for my] [granddaughter|"
        "the church sale|christmas]",
        "i [used to|] do it with {friend:o}", "it's ~[relaxing|fun|satisfying|calming|rewarding]",
        "my [hands|eyes] [aren't|are not] [as good|what they used to be] [anymore|now]",
        "[we|a group of us] [meet|get together] {on weekday} {at store}",
        "i've been doing it {hobby_years} years", "i do some {hobby2} too"}},
      // ----- family (high weight for recall) -----
      {"family.when_meet_so", 0.9, true, false, 2.8, "category:family",
       {"we met {in met_year}", "[oh,|gosh,] [it was|that was] {in met_year}, {when i was met_age}",
        "[a long time ago,|way back,] {in met_year} [i think|]",
        "we got married {in married_year}"},
       {"we met {at met_where}", "we [were|have been] married {years_married} years {?married}",
        "{spouse} passed away {in spouse_death_year} {?widowed}",
        "we had {num_children} kids {?kids}"}},
      {"family.where_meet_so", 0.8, true, false, 2.6, "family.when_meet_so",
       {"we met {at met_where}", "{at met_where} {in hometown}",
        "[oh,|] at [a dance|church|school|work] [i think|], [a long time ago|]"},
       {}},
      {"family.children", 0.6, false, false, 2.8, "category:family",
       {"yes, [we have|i have] {num_children} [kids|children] [and|plus] {num_grandchildren} "
        "grandkids {?grandkids}",
        "{num_children} kids, {children} {?kids}",
        "no, [we|i] [never had|didn't have] [any|] kids {?nokids}"},
       {}},
      {"family.family_nearby", 0.4, false, false, 2.4, "category:family",
       {"{child} lives {in child_town}, [so not too far|about an hour away|so pretty close] "
        "{?kids}",
        "[not really,|no,] [they're all|everybody is] [back east|in california|spread out]"},
       {}},
      {"family.talk_family_member", 0.8, true, false, 2.4, "",
       {"i talked to {member:o} {on weekday}",
        "[oh,|] {member} called [me|] [last week|the other day|on sunday|yesterday]",
        "[i think it was|it was] {on weekday}, we talked [for a while|about an hour|a little]"},
       {"{member} is doing [fine|okay|good]",
        "{member} [has|had] ^[a cold|the flu|a new job|a new baby]",
        "{member} lives {in member_town}", "we [talk|usually talk] [every week|on sundays]"}},
      {"family.family_member_news", 0.6, false, false, 2.4, "family.talk_family_member",
       {"{member} is [busy|doing fine|working a lot|traveling] [i guess|as usual|]",
        "{member} just [bought a house|started a new job|got back from vacation|had a baby]"},
       {}},
      {"family.siblings", 0.5, false, false, 2.4, "",
       {"yes, i [had|have] {num_siblings} [brothers and sisters|siblings] {?siblings}",
        "[i have|i had] {sibling_rel} {sibling} {?siblings}",
        "[no,|] i was [an only child|the only one] {?nosiblings}"},
       {"{sibling} still lives {in hometown} {?siblings}",
        "{sibling} passed away [a few years ago|not long ago] {?siblings}",
        "we grew up [on a farm|in a little house] {in hometown}",
        "i was the [oldest|youngest|middle one] {?siblings}"}},
      {"category:family", 0.6, false, false, 2.8, "",
       {"[well,|oh,] {child} [is|lives] {in child_town} {?kids}",
        "[my family|the family] is [doing fine|all over the place|pretty close]"},
       {"{child} lives {in child_town} {?kids}",
        "{grandchild} [just started college|is in high school|is getting married] {?grandkids}",
        "they [come|visit] [on holidays|at christmas|every sunday]",
        "{child} [calls|calls me] [every week|every day|on sundays] {?kids}",
        "we [had|have] {num_grandchildren} grandkids {?grandkids}",
        "{spouse} and i [met|got married] {in married_year}",
        "[we|the whole family] [get together|got together] at [thanksgiving|christmas|easter]"}},
      // ----- pets -----
      {"pets.have_pets", 0.4, false, false, 2.4, "category:pets",
       {"[yes,|oh yes,] i have a {pet}, {!pet_name} {?pets}",
        "[yes,|] a {pet}, [{pet_his} name is|we call {pet_him}] {!pet_name} {?pets}",
        "[no,|not anymore,] we [had a {pet} for years|used to have a {pet}] {?nopets}"},
       {}},
      {"pets.pet_name", 0.5, false, false, 1.8, "category:pets",
       {"[{pet_his} name is|we call {pet_him}|it's] {!pet_name}",
        "{!pet_name}, [my grandson named {pet_him}|after my aunt|i don't know why]"},
       {}},
      {"pets.how_long_pet", 0.6, true, false, 2.0, "category:pets",
       {"[oh,|] {pet_years} years, [i think|about|]",
        "we got {pet_him} [as a puppy|from the shelter|from my daughter|from a neighbor]"},
       {}},
      {"category:pets", 0.4, false, false, 2.2, "",
       {"[oh,|] {pet_name} is [good company|a good {pet}|getting old]",
        "{!pet_name}? [oh,|] {pet_he}'s [fine|spoiled|a sweetheart]"},
       {"{pet_name} [sleeps|likes to sleep] [on my bed|on the couch|by the fire]",
        "{pet_he} [follows|follows me] everywhere", "{pet_he}'s [getting old|a little deaf] [now|"
                                                     "like me]",
        "i [take|walk] {pet_him} [around the block|to the park] [every day|in the morning]",
        "we [had|always had] [dogs|cats|animals] [growing up|on the farm]"}},
      // ----- confirmation / clarification / goodbye (low weight) -----
      {"confirmation.is_that_right", 0.15, false, false, 1.3, "",
       {"[yes,|yeah,|oh yes,] [that's right|it is|it sure is|that's true]",
        "[uh huh,|mm-hm,] [that's right|that's how it was]"},
       {}},
      {"confirmation.went_to_place", 0.2, false, false, 1.4, "",
       {"[yes,|yeah,] [that's right,|] {asked_place}", "[yes,|mm-hm,] we went {to asked_place}"},
       {}},
      {"confirmation.still_do", 0.2, false, false, 1.5, "",
       {"[yes,|oh yes,] [i still do|every chance i get|not as much as before]",
        "[no,|not anymore,] [i had to stop|my knees won't let me|i gave it up]"},
       {}},
      {"confirmation.had_good_time", 0.15, false, false, 1.4, "",
       {"[oh yes,|yes,] [we had a wonderful time|it was fun|i did|very much]",
        "[it was okay,|pretty good,] [i guess|mostly]"},
       {}},
      {"category:confirmation", 0.15, false, false, 1.3, "",
       {"[yes,|yeah,] [that's right|it is]", "[mm-hm,|uh huh,] [that's it|right]"}, {}},
      {"clarification.say_again", 0.25, false, false, 1.4, "",
       {"[oh,|] i [said|was saying] [that|]", "[sorry,|oh,] [i mean|what i said was]"}, {}},
      {"clarification.elaborate", 0.4, false, false, 2.6, "",
       {"[well,|oh,] [let's see,|you know,|]", "[well,|] [what happened was|the thing is]"}, {}},
      {"clarification.what_makes_you_say", 0.4, false, false, 2.2, "",
       {"[well,|oh,] [just|because of] [the way it looks|the clothes|what i've seen|my "
        "experience]",
        "[i don't know,|] [it just seems that way|that's what i think]"},
       {}},
      {"clarification.why_do_that", 0.35, false, false, 2.0, "",
       {"[well,|] [i needed to|i wanted to|i had to] [get out|get some things|see people]",
        "[it's|it was] [good for me|something to do|what we always did]"},
       {}},
      {"clarification.what_mean", 0.3, false, false, 1.8, "",
       {"[well,|oh,] [i mean|what i mean is]", "[oh,|] [just that|only that]"}, {}},
      {"category:clarification", 0.3, false, false, 1.8, "",
       {"[well,|oh,] [i mean|you know]", "[sorry,|oh,] [what i said was|i was saying]"}, {}},
      {"goodbye", 0.05, false, false, 1.4, "",
       {"[okay,|alright,|oh,] [thank you|thanks], [bye bye|goodbye|see you next time|take care]",
        "[thank you,|] [it was nice talking to you|i enjoyed it], [bye|goodbye|see you]",
        "[okay,|] [same time next week|see you next week], [bye now|goodbye]"},
       {}},
      {"category:goodbye", 0.05, false, false, 1.3, "goodbye", {"[okay,|] [bye|goodbye]"}, {}},
      // ----- unspecified follow-up comments (reactions) -----
      {"unspecified.scheduling", 0.2, false, false, 1.4, "",
       {"[okay,|sure,|that's fine,] [that works for me|i'll be here|same time is good]",
        "[oh,|] [let me check|i have to check] my calendar [but|] [i think it's fine|that should "
        "work]"},
       {}},
      {"unspecified.health", 0.35, false, false, 2.0, "",
       {"[thank you,|yes,] [it's getting better|i'm feeling better|the doctor says i'm doing okay]",
        "[oh,|] [it's|it's just] [old age|my arthritis|my blood pressure], [i guess|you know]"},
       {"i [have|go] to the doctor again {on weekday}",
        "[they|the doctor] [changed|gave me] ^[my pills|new medicine|a new prescription]"}},
      {"unspecified.tech", 0.15, false, false, 1.4, "",
       {"[yes,|oh,] [it does that sometimes|i don't understand these things|it's working now]",
        "[oh,|] [that's okay|no problem], [i can see you|i can hear you] [now|fine]"},
       {}},
      {"category:unspecified", 0.3, false, false, 1.6, "",
       {"[oh,|] [yes,|yeah,] [it was|it is|i think so|it sure is]",
        "[thank you,|oh, thank you,] [i try|i guess|]",
        "[well,|] [i don't know about that|maybe so]", "[oh,|] [you're right|that's true]",
        "[mm-hm,|yes,] [it was|it really was] ~[nice|good|wonderful|something]"},
       {}},
  };
  return kIntents;
}

const std::vector<std::string_view>& DriftClauses() {
  static const std::vector<std::string_view> v = {
      "[anyway,|oh, and|you know,|] {grandchild} [is|is going to be] [in a play|graduating|"
      "getting married] [next month|this summer] {?grandkids}",
      "my [knees have been|back has been|hip has been] [bothering me|giving me trouble]",
      "i have to [go|get] to the doctor [next week|on {weekday}]",
      "{spouse} [used to|always used to] [say|tell me] [that|the same thing]",
      "we [used to live|lived] {in hometown} [when the kids were little|years ago]",
      "{pet_name} [needs|has to go] to the vet {?pets}",
      "i [made|baked] [cookies|a pie|bread] for [church|the neighbors|the grandkids]",
      "[oh,|] that reminds me, {child} [called|is coming] [this week|on sunday] {?kids}",
      "[when i was|back when i was] {job} we [did|had] [things like that|a lot of that]",
      "my [mother|father] [used to|would always] [say|do] that",
      "[the other day|yesterday] i [saw|watched] {show}",
      "i [need to|have to] [call|write to] {friend:o}",
      "we [went|used to go] {to place} [a long time ago|years ago|once]",
  };
  return v;
}

const std::vector<std::string_view>& ForgetClauses() {
  static const std::vector<std::string_view> v = {
      "[oh,|gosh,|] i don't remember",
      "[oh,|] i forget",
      "i'm forgetting [now|already|]",
      "i can't think of it [right now|now]",
      "it's on the tip of my tongue",
      "[i don't know,|] it's been so long",
      "where did i go, i'm trying to think",
      "[hmm,|well,] let me think, [i don't|i can't] [remember|recall]",
      "[oh,|] my memory [isn't what it used to be|is not so good]",
  };
  return v;
}

const std::vector<std::string_view>& EmptyPictureClauses() {
  static const std::vector<std::string_view> v = {
      "there's some stuff there",
      "and there's a thing over there",
      "i don't know what that is",
      "there's some people doing something",
      "it's kind of hard to see",
      "[lots of|all kinds of] things going on",
      "and then there's [that|this] thing",
      "something [over here|back there]",
  };
  return v;
}

const std::vector<std::string_view>& ShortTags() {
  static const std::vector<std::string_view> v = {
      "[i think so,|] [yeah|yes]", "that's about it", "[you know,|] [i guess|i suppose]",
      "[well,|] that's what i think", "[yes,|] [it is|it was] ~[nice|good|fine]",
  };
  return v;
}

const std::vector<std::string_view>& Openers() {
  static const std::vector<std::string_view> v = {
      "well,", "oh,", "oh gosh,", "let's see,", "hmm,", "yeah,", "you know,", "gee,", "oh boy,",
      "well, let me see,",
  };
  return v;
}

const std::vector<std::string_view>& Closers() {
  static const std::vector<std::string_view> v = {
      "so yeah", "you know", "i guess", "anyway", "that's about it", "so",
  };
  return v;
}

// ---------------------------------------------------------------------------
// Personal facts
// ---------------------------------------------------------------------------
const std::vector<Occupation>& Occupations() {
  static const std::vector<Occupation> v = {
      {"teaching", true, "a teacher", {"lincoln elementary", "the high school", "a little country school", "the junior high"},
       {"grading papers", "teaching the third graders", "reading to the kids", "planning lessons"}},
      {"being a teacher", true, "a school teacher", {"the grade school", "washington elementary"},
       {"teaching math", "running the school play", "teaching the little ones to read"}},
      {"nursing", true, "a nurse", {"providence hospital", "the hospital", "saint vincent's", "a nursing home"},
       {"taking care of patients", "working the night shift", "giving shots", "helping the doctors"}},
      {"being a nurse", true, "a nurse", {"good samaritan", "the county hospital"},
       {"working in the maternity ward", "taking care of the old folks", "night shifts"}},
      {"farming", true, "a farmer", {"our farm", "the family farm", "a dairy farm"},
       {"milking the cows", "putting up hay", "driving the tractor", "harvesting wheat"}},
      {"engineering", true, "an engineer", {"tektronix", "the highway department", "an engineering firm"},
       {"designing bridges", "drawing up plans", "testing equipment"}},
      {"accounting", true, "an accountant", {"a firm downtown", "the county", "a big company"},
       {"doing taxes", "balancing the books", "the payroll"}},
      {"sales", true, "in sales", {"meier and frank", "a car dealership", "a furniture store"},
       {"selling shoes", "calling on customers", "selling cars"}},
      {"bookkeeping", true, "a bookkeeper", {"a lumber company", "a hardware store", "my husband's business"},
       {"keeping the books", "doing payroll", "sending out bills"}},
      {"secretarial work", true, "a secretary", {"the county office", "a law office", "the school district"},
       {"typing letters", "answering the phones", "taking dictation"}},
      {"the navy", true, "in the navy", {"the shipyard", "a destroyer", "the naval base"},
       {"working on the ships", "fixing radios", "working in the engine room"}},
      {"the post office", true, "a mail carrier", {"the post office", "the main post office downtown"},
       {"delivering mail", "sorting letters", "driving the mail route"}},
      {"real estate", true, "a real estate agent", {"an office in town", "coldwell banker"},
       {"selling houses", "showing homes", "open houses on the weekend"}},
      {"carpentry", true, "a carpenter", {"a construction company", "my own shop"},
       {"building houses", "framing", "cabinet work"}},
      {"truck driving", true, "a truck driver", {"a freight company", "consolidated freightways"},
       {"hauling freight", "driving long haul", "delivering lumber"}},
      {"banking", true, "a bank teller", {"first national bank", "the bank", "us bank"},
       {"counting money", "helping customers", "making loans"}},
      {"social work", true, "a social worker", {"the county", "the state"},
       {"visiting families", "helping kids find homes", "paperwork for the families"}},
      {"being a librarian", true, "a librarian", {"the public library", "the college library"},
       {"ordering books", "story time for the kids", "helping people find things"}},
      {"law", true, "a lawyer", {"a law firm downtown", "my own practice"},
       {"writing contracts", "going to court", "wills and estates"}},
      {"medicine", true, "a doctor", {"the clinic", "kaiser", "the hospital"},
       {"seeing patients", "delivering babies", "house calls"}},
      {"working at boeing", true, "a machinist", {"boeing", "the boeing plant"},
       {"building airplanes", "running the lathe", "making parts"}},
      {"the phone company", true, "an operator", {"the phone company", "pacific bell"},
       {"connecting calls", "working the switchboard", "long distance calls"}},
      {"the restaurant business", true, "a cook", {"our restaurant", "a diner downtown"},
       {"cooking breakfast", "waiting tables", "running the kitchen"}},
      {"being a homemaker", true, "a homemaker", {"home", "home with the kids"},
       {"raising the kids", "cooking and cleaning", "canning and sewing"}},
      {"insurance", true, "an insurance agent", {"state farm", "an insurance office"},
       {"selling policies", "handling claims", "visiting clients"}},
      {"being a mechanic", true, "a mechanic", {"a garage", "the ford dealer", "my own shop"},
       {"fixing cars", "rebuilding engines", "working on trucks"}},
      {"construction", true, "in construction", {"a construction company", "the dam project"},
       {"pouring concrete", "running the crane", "building roads"}},
      // Not in the catalogue's <occupation> lexicon (import must still cope).
      {"pharmacy", false, "a pharmacist", {"the drugstore", "rexall drug"},
       {"filling prescriptions", "talking to customers about their medicine"}},
      {"the railroad", false, "on the railroad", {"the union pacific", "the rail yard"},
       {"working on the trains", "switching cars", "fixing the tracks"}},
      {"hairdressing", false, "a hairdresser", {"a beauty shop", "my own salon"},
       {"cutting hair", "doing perms", "setting hair"}},
      {"the cannery", false, "at the cannery", {"the cannery", "the fruit cannery"},
       {"canning peaches", "running the line", "sorting fruit"}},
      {"drafting", false, "a draftsman", {"an architect's office", "the engineering department"},
       {"drawing blueprints", "drafting plans"}},
      {"dental hygiene", false, "a dental hygienist", {"a dentist's office", "a dental clinic"},
       {"cleaning teeth", "taking x-rays"}},
  };
  return v;
}

const std::vector<Hobby>& Hobbies() {
  static const std::vector<Hobby> v = {
      {"gardening", true, {"tomatoes and beans", "mostly roses", "vegetables mostly", "flowers, dahlias mostly"}},
      {"painting", true, {"watercolors", "landscapes mostly", "oils, mostly barns and trees"}},
      {"knitting", true, {"scarves for the grandkids", "socks", "baby blankets", "sweaters"}},
      {"reading", true, {"mysteries", "historical novels", "westerns", "biographies"}},
      {"quilting", true, {"baby quilts", "the old patterns", "quilts for the church sale"}},
      {"woodworking", true, {"birdhouses", "furniture", "little toys for the grandkids"}},
      {"cooking", true, {"soups and stews", "italian food", "the old family recipes"}},
      {"baking", true, {"pies", "bread", "cookies for church"}},
      {"crossword puzzles", true, {"the one in the paper every morning", "the big sunday crossword"}},
      {"jigsaw puzzles", true, {"thousand piece ones", "the big ones with landscapes"}},
      {"photography", true, {"birds", "flowers", "pictures of the grandkids"}},
      {"genealogy", true, {"my family tree", "my mother's side of the family", "old records from norway"}},
      {"playing cards", true, {"bridge", "pinochle", "cribbage", "canasta"}},
      {"volunteering", true, {"at the hospital", "at the food bank", "at the library"}},
      {"singing", true, {"in the church choir", "with a little group at the senior center"}},
      {"crocheting", true, {"afghans", "dishcloths", "little animals for the kids"}},
      {"sewing", true, {"my own clothes", "curtains", "clothes for the great grandkids"}},
      {"sudoku", true, {"the hard ones", "the one in the paper"}},
      {"bird watching", false, {"the birds at my feeder", "ducks down at the river"}},
      {"ceramics", false, {"bowls and mugs", "little figurines"}},
      {"rug hooking", false, {"small rugs", "wall hangings"}},
  };
  return v;
}

const std::vector<Show>& Shows() {
  static const std::vector<Show> v = {
      {"jeopardy", true, "people answering questions to win money"},
      {"wheel of fortune", true, "they spin the wheel and guess the letters"},
      {"the news", true, "what's going on in the world"},
      {"sixty minutes", true, "stories about people and scandals"},
      {"dancing with the stars", true, "celebrities dancing with the professionals"},
      {"downton abbey", true, "an english family and their servants"},
      {"the voice", true, "people singing and the judges pick"},
      {"antiques roadshow", true, "people bring in old things and they tell you what it's worth"},
      {"the price is right", true, "guessing the prices of things"},
      {"ncis", true, "navy detectives solving murders"},
      {"law and order", true, "detectives and lawyers"},
      {"the golden girls", true, "four old gals living together in florida"},
      {"this old house", true, "fixing up old houses"},
      {"the great british baking show", true, "people baking cakes in a big tent"},
      {"masterpiece theatre", true, "english dramas"},
      {"the blazers game", true, "basketball"},
      {"the seahawks game", true, "football"},
      {"the lawrence welk show", true, "music and dancing, the old songs"},
      {"the evening news", true, "the news and the weather"},
      {"blue bloods", false, "a family of police officers in new york"},
      {"murder she wrote", false, "a lady who writes mysteries and solves murders"},
      {"the andy griffith show", false, "a sheriff in a little town"},
  };
  return v;
}

const std::vector<Picture>& Pictures() {
  static const std::vector<Picture> v = {
      {"family_car",
       {"a family standing by an old car", "a man with a hat", "a lady in a long dress",
        "a dirt road", "some kids sitting on the running board", "a dog by the wheel",
        "a farmhouse in the back", "a big tree"},
       {{"old car", "getting around, going to town on sundays"},
        {"car", "driving to town"},
        {"hat", "keeping the sun off"},
        {"dress", "going to church"}},
       1915, 1932, {"out in the country", "a farm in the midwest", "kansas or nebraska"},
       {"a family on a sunday drive", "farm people", "a family, maybe my uncle lou"}, 5, 9},
      {"streetcar",
       {"a streetcar full of people", "men in top hats", "a horse and buggy", "a brick building",
        "people waiting on the corner", "a man selling newspapers", "telephone poles",
        "a lady with a parasol"},
       {{"streetcar", "getting around town, going to work"},
        {"trolley", "taking people downtown"},
        {"top hat", "dressing up"},
        {"parasol", "keeping the sun off"}},
       1898, 1925, {"a big city, maybe portland", "san francisco", "back east somewhere"},
       {"people going to work", "city people", "shoppers downtown"}, 40, 70},
      {"train_station",
       {"a steam engine with smoke coming out", "people waving", "soldiers in uniform",
        "a lady with a suitcase", "a station platform", "a conductor", "kids running around"},
       {{"steam engine", "pulling the train"},
        {"train", "taking people across the country"},
        {"basket", "carrying food for the trip"}},
       1917, 1945, {"a train station", "union station", "a little town station"},
       {"soldiers going off to the war", "families saying goodbye", "travelers"}, 100, 300},
      {"beach",
       {"people at the beach", "beach umbrellas", "ladies in old bathing suits",
        "a boardwalk", "kids building a sand castle", "a lifeguard stand", "the ocean",
        "a man selling ice cream"},
       {{"umbrella", "keeping the sun off"},
        {"boat", "fishing or taking people out"},
        {"rowboat", "rowing out to fish"}},
       1948, 1962, {"the oregon coast", "seaside", "california", "atlantic city"},
       {"families on vacation", "young people", "a bunch of friends"}, 4, 8},
      {"farm",
       {"a tractor in a field", "a big red barn", "men pitching hay", "a windmill", "some cows",
        "a lady hanging laundry", "a wheat field", "a dog chasing chickens"},
       {{"tractor", "plowing the fields"},
        {"barn", "keeping the animals and the hay"},
        {"windmill", "pumping water"},
        {"wheelbarrow", "hauling dirt and manure"}},
       1930, 1950, {"a farm in iowa", "eastern oregon", "the midwest", "a farm like ours"},
       {"a farm family", "farm hands", "neighbors helping with the harvest"}, 2, 3},
      {"kitchen",
       {"a lady at a big stove", "an icebox", "a kitchen table with a checkered cloth",
        "a sewing machine in the corner", "kids at the table", "jars of canned fruit",
        "a radio on the shelf"},
       {{"stove", "cooking and heating the house"},
        {"icebox", "keeping the food cold before refrigerators"},
        {"sewing machine", "making clothes"},
        {"phonograph", "playing records"}},
       1935, 1955, {"a farmhouse kitchen", "somebody's house", "a kitchen like my mother's"},
       {"a mother and her kids", "a family at supper time", "a housewife"}, 0, 0},
      {"ship",
       {"a big ship at the dock", "people waving from the deck", "a lighthouse",
        "men loading trunks", "seagulls", "a little rowboat", "flags on the ship"},
       {{"ship", "bringing people across the ocean"},
        {"lighthouse", "warning the ships away from the rocks"},
        {"rowboat", "getting to shore"},
        {"canoe", "paddling on the river"}},
       1905, 1930, {"a harbor back east", "new york, maybe ellis island", "astoria"},
       {"immigrants", "people going on a trip", "sailors"}, 500, 2000},
      {"covered_wagon",
       {"a covered wagon", "oxen pulling it", "a family walking along", "a man with a rifle",
        "a woman in a bonnet", "mountains in the back", "a butter churn tied on the side"},
       {{"covered wagon", "moving west, carrying everything they owned"},
        {"wagon", "carrying their things"},
        {"butter churn", "making butter"},
        {"basket", "carrying food"}},
       1850, 1880, {"the oregon trail", "out west", "the plains somewhere"},
       {"pioneers", "a family moving west", "settlers"}, 4, 6},
      {"balloon",
       {"a hot air balloon", "a big crowd watching", "a blimp up in the sky", "a brass band",
        "kids on their dads' shoulders", "a fair with tents"},
       {{"hot air balloon", "giving rides at the fair"},
        {"blimp", "advertising, flying over the games"},
        {"tent", "selling things at the fair"}},
       1925, 1940, {"a county fair", "the state fair in salem", "a big field outside of town"},
       {"people at the fair", "townspeople", "families on a holiday"}, 2, 6},
  };
  return v;
}

const std::vector<std::string_view>& FemaleNames() {
  static const std::vector<std::string_view> v = {
      "mary", "dorothy", "helen", "betty", "margaret", "ruth", "virginia", "doris", "mildred",
      "frances", "jean", "shirley", "barbara", "patricia", "joan", "carol", "nancy", "lois",
      "marjorie", "evelyn", "norma", "alice", "irene", "louise", "phyllis", "gladys"};
  return v;
}
const std::vector<std::string_view>& MaleNames() {
  static const std::vector<std::string_view> v = {
      "robert", "james", "john", "bill", "richard", "charles", "don", "george", "tom", "joe",
      "frank", "ed", "harold", "ray", "walter", "jack", "ken", "paul", "gerald", "roy", "ralph",
      "earl", "bob", "jim", "dick", "lloyd", "vern", "howard"};
  return v;
}
const std::vector<std::string_view>& ChildFemaleNames() {
  static const std::vector<std::string_view> v = {
      "susan", "linda", "debbie", "karen", "lisa", "julie", "cindy", "kathy", "janet",
      "diane", "sharon", "pam", "teresa", "laura", "donna", "brenda"};
  return v;
}
const std::vector<std::string_view>& ChildMaleNames() {
  static const std::vector<std::string_view> v = {
      "michael", "david", "mark", "steve", "jeff", "tom", "greg", "brian", "scott", "gary",
      "dan", "kevin", "randy", "tim", "rick", "larry"};
  return v;
}
const std::vector<std::string_view>& GrandchildFemaleNames() {
  static const std::vector<std::string_view> v = {
      "jessica", "ashley", "emily", "sarah", "megan", "amanda", "hannah", "kayla", "brittany",
      "lauren", "rachel", "katie", "olivia", "emma", "chloe"};
  return v;
}
const std::vector<std::string_view>& GrandchildMaleNames() {
  static const std::vector<std::string_view> v = {
      "matthew", "josh", "tyler", "ryan", "kyle", "justin", "brandon", "jacob", "nathan", "zach",
      "ethan", "austin", "connor", "logan", "dylan"};
  return v;
}
const std::vector<std::string_view>& PetNames() {
  static const std::vector<std::string_view> v = {
      "buddy", "max", "lucy", "daisy", "molly", "sadie", "tiger", "smokey", "charlie", "ginger",
      "pepper", "muffin", "rusty", "duke", "princess", "boots", "sammy", "peanut"};
  return v;
}
const std::vector<std::string_view>& PetKinds() {
  static const std::vector<std::string_view> v = {
      "dog", "cat", "dog", "cat", "parakeet", "poodle", "terrier", "lab", "tabby", "canary",
      "cocker spaniel", "dachshund", "goldfish", "beagle"};
  return v;
}
const std::vector<std::string_view>& Hometowns() {
  static const std::vector<std::string_view> v = {
      "a little town in iowa", "chicago", "spokane", "boise", "a farm in nebraska",
      "minneapolis", "pittsburgh", "salt lake city", "eugene", "tacoma", "milwaukee", "denver",
      "a small town in kansas", "detroit", "saint louis", "fargo", "portland", "the dalles",
      "pendleton", "a little place in montana", "brooklyn", "klamath falls"};
  return v;
}
const std::vector<std::string_view>& Towns() {
  static const std::vector<std::string_view> v = {
      "portland", "beaverton", "gresham", "lake oswego", "tigard", "hillsboro", "milwaukie",
      "tualatin", "vancouver", "oregon city", "west linn", "forest grove"};
  return v;
}
const std::vector<std::string_view>& TravelPlaces() {
  static const std::vector<std::string_view> v = {
      "hawaii", "alaska", "europe", "italy", "ireland", "germany", "england", "mexico",
      "canada", "the grand canyon", "yellowstone", "san francisco", "las vegas", "florida",
      "arizona", "new york", "the oregon coast", "mount hood", "california", "japan",
      "yosemite", "branson", "the black hills", "nova scotia", "scotland"};
  return v;
}
const std::vector<std::string_view>& Stores() {
  static const std::vector<std::string_view> v = {
      "fred meyer", "costco", "safeway", "albertsons", "the library", "the senior center",
      "the grocery store", "the doctor's office", "church", "the mall", "the park",
      "the community center", "the farmers market", "walgreens", "the bank", "the post office",
      "the hair salon", "winco"};
  return v;
}
const std::vector<std::string_view>& MealPlaces() {
  static const std::vector<std::string_view> v = {
      "the diner", "olive garden", "the senior center", "my daughter's house", "shari's",
      "a chinese place", "the old spaghetti factory", "elmer's", "a little mexican place",
      "the club"};
  return v;
}
const std::vector<std::string_view>& FirstJobs() {
  static const std::vector<std::string_view> v = {
      "the soda fountain", "a dime store", "the cannery", "my dad's store", "a neighbor's farm",
      "the movie theater", "a drugstore", "the telephone office", "a bakery", "a gas station",
      "the woolworth's downtown", "a shoe store"};
  return v;
}
const std::vector<std::string_view>& MetWheres() {
  static const std::vector<std::string_view> v = {
      "a dance", "church", "school", "work", "the roller rink", "a friend's wedding",
      "college", "a church picnic", "the county fair", "a blind date"};
  return v;
}
const std::vector<std::string_view>& Activities() {
  static const std::vector<std::string_view> v = {
      "walking", "grocery shopping", "swimming", "bowling", "line dancing", "fishing",
      "golfing", "bird watching", "water aerobics", "shopping", "running errands", "exercising",
      "hiking", "strolling", "window shopping", "square dancing", "thrift shopping",
      "mall walking", "to tai chi"};
  return v;
}
const std::vector<std::string_view>& Foods() {
  static const std::vector<std::string_view> v = {
      "spaghetti", "a sandwich", "pot roast", "chicken and rice", "soup", "a salad",
      "meatloaf", "fish", "pork chops", "tuna casserole", "pancakes", "a hamburger"};
  return v;
}
const std::vector<std::string_view>& Movies() {
  static const std::vector<std::string_view> v = {
      "the sound of music", "gone with the wind", "casablanca", "the wizard of oz",
      "singing in the rain", "it's a wonderful life", "the music man", "south pacific",
      "roman holiday", "the quiet man", "ben hur", "west side story"};
  return v;
}
const std::vector<std::string_view>& Books() {
  static const std::vector<std::string_view> v = {
      "a mystery", "a book about the civil war", "a western", "a romance novel", "the bible",
      "a book about lewis and clark", "an agatha christie", "a biography of truman",
      "a book my daughter gave me"};
  return v;
}
const std::vector<std::string_view>& MusicKinds() {
  static const std::vector<std::string_view> v = {
      "country music", "the big bands", "classical music", "gospel", "the oldies",
      "frank sinatra", "elvis", "jazz", "polkas", "hymns"};
  return v;
}
const std::vector<std::string_view>& Weekdays() {
  static const std::vector<std::string_view> v = {"monday", "tuesday", "wednesday", "thursday",
                                                  "friday", "saturday", "sunday"};
  return v;
}
const std::vector<std::string_view>& Clocks() {
  static const std::vector<std::string_view> v = {"six", "six thirty", "seven", "seven thirty",
                                                  "eight", "five thirty", "nine"};
  return v;
}
const std::vector<std::string_view>& Wages() {
  static const std::vector<std::string_view> v = {
      "fifty cents an hour", "a dollar an hour", "seventy five cents an hour",
      "twenty five cents an hour", "a dollar and a quarter an hour", "thirty cents an hour"};
  return v;
}

}  // namespace screener::synth
