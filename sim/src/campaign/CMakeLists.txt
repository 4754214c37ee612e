target_sources(cbfnav_sim PRIVATE
  campaign.cc)
